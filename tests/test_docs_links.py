"""Every relative link and image in the project's Markdown leads somewhere: the file exists, the #anchor is a heading.

The README was split into docs/*.md as it grew; a section renamed or moved breaks links silently on
GitHub, so this checks them the way GitHub resolves them (heading slugs, paths relative to the page).
"""

from __future__ import annotations

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
#: The pages a reader follows: the README, the docs, the shipped runs' index and reports.
PAGES = sorted({ROOT / "README.md", ROOT / "runs" / "README.md", *ROOT.glob("docs/*.md"), *ROOT.glob("docs/results/**/*.md")})

_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")  # links and images
_HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
_FENCE = re.compile(r"^\s*```")


def prose_lines(markdown: str) -> list[str]:
    """The page's lines outside fenced code blocks (a ``# comment`` in a shell block is no heading)."""
    lines, fenced = [], False
    for line in markdown.splitlines():
        if _FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            lines.append(line)
    return lines


def github_slug(heading: str) -> str:
    """The anchor GitHub gives a heading: markup dropped, lower case, punctuation out, spaces to hyphens."""
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link in a heading keeps its text
    text = text.replace("`", "").lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page: pathlib.Path) -> set[str]:
    """Every heading's anchor on the page, with GitHub's -1, -2 suffixes for repeated headings."""
    seen: dict[str, int] = {}
    found = set()
    for line in prose_lines(page.read_text()):
        match = _HEADING.match(line)
        if not match:
            continue
        slug = github_slug(match.group(2))
        count = seen.get(slug, 0)
        found.add(slug if count == 0 else f"{slug}-{count}")
        seen[slug] = count + 1
    return found


def relative_links(page: pathlib.Path) -> list[str]:
    text = "\n".join(prose_lines(page.read_text()))
    text = re.sub(r"`[^`\n]*`", "", text)  # inline code shows link syntax, it is none
    return [t for t in _LINK.findall(text) if not re.match(r"[a-z][a-z0-9+.-]*:", t)]


def test_slug_follows_github() -> None:
    assert github_slug("Results of `recommended.yaml` (measured 2026-12-17)") == "results-of-recommendedyaml-measured-2026-12-17"
    assert github_slug("Physics and control (paper Section 4)") == "physics-and-control-paper-section-4"
    assert github_slug("The joint-limit band's floor (2% joint noise from q0)") == "the-joint-limit-bands-floor-2-joint-noise-from-q0"


def test_checker_finds_a_broken_anchor(tmp_path: pathlib.Path) -> None:
    page = tmp_path / "page.md"
    page.write_text("# Top\n\n```bash\n# not a heading\n```\n\n## Next part\n\n[ok](#next-part) [bad](#not-a-heading) `[code](#x)`\n")
    assert anchors(page) == {"top", "next-part"}
    assert relative_links(page) == ["#next-part", "#not-a-heading"]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page: pathlib.Path) -> None:
    broken = []
    for target in relative_links(page):
        path, _, anchor = target.partition("#")
        linked = (page.parent / path).resolve() if path else page
        if not linked.exists():
            broken.append(f"{target}: no file {linked.relative_to(ROOT) if linked.is_relative_to(ROOT) else linked}")
        elif anchor and linked.suffix == ".md" and anchor not in anchors(linked):
            broken.append(f"{target}: no heading with that anchor in {linked.relative_to(ROOT)}")
    assert not broken, f"{page.relative_to(ROOT)} has broken links:\n" + "\n".join(broken)
