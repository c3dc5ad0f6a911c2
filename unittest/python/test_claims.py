# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The claims table of doc/gallery.md (python/meso_luciani/claims.py): it reads every claim's
numbers from the committed page, names tests that exist, is the table the page holds, and the
README's summary gives its counts."""

import re

import pytest

from conftest import ROOT, version_independent

from meso_luciani import claims

pytestmark = version_independent

PAGE = (ROOT / "doc" / "gallery.md").read_text()


@pytest.mark.parametrize("claim", claims.CLAIMS, ids=lambda c: c.claim[:40])
def test_each_claim_reads_its_numbers_from_its_section(claim):
    """Fails when a section's wording no longer says what the claim reads (Unreadable)."""
    numbers, verdict = claim.row(PAGE)
    assert numbers and verdict in claims.VERDICTS


@pytest.mark.parametrize("claim", [c for c in claims.CLAIMS if c.test != "none"],
                         ids=lambda c: c.test.split("::")[-1][:50])
def test_each_named_test_exists(claim):
    path, name = claim.test.split("::")
    assert re.search(rf"^def {re.escape(name)}\(", (ROOT / path).read_text(), re.M), claim.test


def test_the_page_holds_the_table_its_sections_give():
    """Fails when a measurement changed and the table was not regenerated
    (python -m meso_luciani.claims)."""
    lines, _ = claims.table(PAGE)
    assert "\n".join(lines) in PAGE


def test_the_readme_gives_the_tables_counts():
    _, counts = claims.table(PAGE)
    readme = (ROOT / "README.md").read_text()
    expected = ", ".join(f"{counts[v]} {v}" for v in claims.VERDICTS)
    assert f"{len(claims.CLAIMS)} claims: {expected}" in " ".join(readme.split())


def test_a_missing_section_is_unreadable_not_a_silent_row():
    page = PAGE.replace("## gas-jets", "## gases")
    with pytest.raises(claims.Unreadable):
        claims.CLAIMS[0].row(page)
    with pytest.raises(claims.Unreadable):
        claims.CLAIMS[0].row(PAGE.replace("the gas in the middle has KS", "the gas has KS"))


def test_a_study_that_publishes_its_section_rewrites_the_table(tmp_path, capsys):
    """A study's section changed (its pile rising instead of sinking) and published into a
    copy of the page: the copy's claims row reads the new number.  Fails if publish leaves the
    table stale, which the test above would then report on the real page."""
    from meso_luciani.docs import publish
    page = tmp_path / "gallery.md"
    page.write_text(PAGE)
    start = PAGE.index("<!-- paste-folds: written by")
    end = PAGE.index("<!-- /paste-folds -->") + len("<!-- /paste-folds -->")
    lines = re.sub(r"(\| pile height \| [0-9.]+ \| )-", r"\1+", PAGE[start:end]).split("\n")
    publish(lines, str(page), "paste-folds")
    row = next(line for line in page.read_text().split("\n")
               if line.startswith("| The folds regress"))
    assert "height +" in row and "height -" not in row, row
