"""References to docs/VALIDATION.md name sections it has: its table of contents links to its own headers, and
every ``docs/VALIDATION.md, "Section"`` in the README, the code, the configs and the benchmarks names the start
of one of its section titles.  The images the README and docs/VALIDATION.md show exist."""

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
VALIDATION = REPO / "docs" / "VALIDATION.md"
SOURCES = ["README.md", "rotorcore", "pipeline", "tests", "benchmarks", "conf"]


def _headers():
    return [line[3:].strip() for line in VALIDATION.read_text().splitlines() if line.startswith("## ")]


def _anchor(title: str) -> str:
    """GitHub's anchor for a header: lower case, punctuation other than - and _ dropped, spaces to -."""
    return re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")


def _files():
    for name in SOURCES:
        path = REPO / name
        paths = [path] if path.is_file() else sorted(path.rglob("*"))
        yield from (p for p in paths if p.suffix in (".py", ".md", ".yaml") and p != Path(__file__).resolve())


def test_validation_contents_link_to_its_headers():
    headers = _headers()
    assert len(headers) >= 10
    links = re.findall(r"^- \[(.+)\]\(#([^)]+)\)$", VALIDATION.read_text(), re.M)
    assert [title for title, _ in links] and sorted(t for t, _ in links) == sorted(headers)
    for title, anchor in links:
        assert anchor == _anchor(title), title


def test_references_name_existing_sections():
    headers = [" ".join(h.split()).lower() for h in _headers()]
    pattern = re.compile(r'docs/VALIDATION\.md(?:, |\'s\s+)"([^"]+)"')
    found = 0
    for path in _files():
        text = path.read_text()
        for match in pattern.finditer(text):
            name = " ".join(match.group(1).split()).lower()
            found += 1
            assert any(h.startswith(name) for h in headers), f"{path.relative_to(REPO)}: no section {name!r}"
    assert found >= 5          # the README and the code do point into it


def test_images_in_the_docs_exist():
    images = 0
    for doc in (REPO / "README.md", VALIDATION):
        for target in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", doc.read_text()):
            images += 1
            assert (doc.parent / target).is_file(), f"{doc.name}: missing image {target}"
    assert images >= 3
