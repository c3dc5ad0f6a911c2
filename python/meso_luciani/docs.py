# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""Sections of doc pages that a study writes itself, between its own markers, so that a study
rerun alone rewrites its section and leaves the rest of the page as it was."""

import re


def section(name, writer, lines):
    """The lines of a section, between "<!-- NAME: written by WRITER -->" and "<!-- /NAME -->"."""
    return [f"<!-- {name}: written by {writer} -->", *lines, f"<!-- /{name} -->"]


# A page's closing section, which new sections go before (doc/gallery.md's, as gallery.py
# writes it last).
CLOSING = "## Where this differs from the paper"


def replace_section(page, name, lines, closing=CLOSING):
    """Put `lines` (from section()) in place of the page's section NAME; a new one goes before
    the page's closing section, or at its end."""
    text = page.read_text()
    block = "\n".join(lines) + "\n"
    pattern = re.compile(rf"<!-- {re.escape(name)}:.*?<!-- /{re.escape(name)} -->\n", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: block, text)
    elif closing and f"\n{closing}\n" in text:
        text = text.replace(f"\n{closing}\n", f"\n{block}\n{closing}\n", 1)
    else:
        text = text.rstrip("\n") + "\n\n" + block
    page.write_text(text)


def run_time(elapsed, run_seconds, cores=2):
    """How long a study took, for its section: the wall time of the run that wrote it, or, when
    redrawn from its CSVs, the sum of its runs' own wall times over the cores that ran them."""
    if elapsed:
        return f"{elapsed / 60:.0f} min on {cores} cores"
    return f"{run_seconds / 60 / cores:.0f} min on {cores} cores, from the CSV's wall_s"


def rerun_line(name, took, csv):
    """The sentence of a study's section that says how it was made and how to redraw it."""
    return (f"`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.studies {name}` ({took}; "
            f"`--from-csv` redraws this from `examples/{csv.parent.name}/{csv.name}`).")


def publish(lines, gallery, name):
    """Print a study's section, and put it in the page `gallery` (a path; empty: nowhere),
    whose claims table (where it has one) then reads the new numbers."""
    import pathlib
    print("\n".join(lines))
    if gallery:
        replace_section(pathlib.Path(gallery), name, lines)
        from meso_luciani import claims
        claims.refresh(pathlib.Path(gallery))


def write_rows(path, columns, rows):
    """A study's CSV: `columns` of each row (a dict), in that order."""
    import csv
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, columns)
        writer.writeheader()
        writer.writerows({k: r[k] for k in columns} for r in rows)


def read_rows(path, text=(), flags=()):
    """A study's CSV back as dicts: the `text` columns as strings, the `flags` as booleans
    (written True / False), every other column as a float."""
    import csv
    with open(path) as f:
        return [{k: (v if k in text else v == "True" if k in flags else float(v))
                 for k, v in r.items()} for r in csv.DictReader(f)]
