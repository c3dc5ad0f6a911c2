# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Sections of doc pages that a study writes itself, between its own markers, so that a study
rerun alone rewrites its section and leaves the rest of the page as it was."""

import re


def section(name, writer, lines):
    """The lines of a section, between "<!-- NAME: written by WRITER -->" and "<!-- /NAME -->"."""
    return [f"<!-- {name}: written by {writer} -->", *lines, f"<!-- /{name} -->"]


def replace_section(page, name, lines):
    """Put `lines` (from section()) in place of the page's section NAME, or at its end."""
    text = page.read_text()
    block = "\n".join(lines) + "\n"
    pattern = re.compile(rf"<!-- {re.escape(name)}:.*?<!-- /{re.escape(name)} -->\n", re.S)
    page.write_text(pattern.sub(lambda _: block, text) if pattern.search(text)
                    else text.rstrip("\n") + "\n\n" + block)
