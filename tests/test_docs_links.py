"""The documents the code and the bundled configs point to exist: every docs/... path named in
granlab/ and configs/, every 'docs/model.md section N' and every README section named by its
title ('README, "Title"')."""

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DOC_PATH = re.compile(r"docs/[A-Za-z0-9_./-]*[A-Za-z0-9_/]")
SECTION = re.compile(r"(docs/model(?:_choices)?\.md),? sections? (\d+(?:\.\d+)*)")
README_SECTION = re.compile(r"README(?:\.md)?,\s*(?:#\s*)?\"([^\"]+)\"")


def _sources():
    """(path, text) of every Python file in granlab/ and every YAML file in configs/."""
    files = sorted((REPO / "granlab").rglob("*.py")) + sorted((REPO / "configs").rglob("*.yaml"))
    return [(p, p.read_text(encoding="utf-8")) for p in files if "__pycache__" not in p.parts]


def _headings(path: Path) -> list[str]:
    return [ln.lstrip("#").strip() for ln in path.read_text(encoding="utf-8").splitlines() if ln.startswith("#")]


def _flat(text: str) -> str:
    """Comment and docstring text with its line breaks and comment marks removed, so that a reference
    broken across two lines is read whole."""
    return re.sub(r"\s*\n\s*(#\s*)?", " ", text)


def test_every_docs_path_exists():
    named = {(m.group(0).rstrip("./"), p.relative_to(REPO)) for p, t in _sources() for m in DOC_PATH.finditer(t)}
    assert len(named) >= 10  # the scan finds the references (docs/model.md, docs/hardening_scale.md, ...)
    missing = sorted(f"{where}: {doc}" for doc, where in named if not (REPO / doc).exists())
    assert not missing, missing


def test_every_model_md_section_exists():
    cited = {(m.group(1), m.group(2), p.relative_to(REPO)) for p, t in _sources() for m in SECTION.finditer(_flat(t))}
    assert any(doc == "docs/model.md" for doc, _, _ in cited)
    numbers = {doc: {h.split()[0].rstrip(".") for h in _headings(REPO / doc) if h[:1].isdigit()}
               for doc in {c[0] for c in cited}}
    missing = sorted(f"{where}: {doc} section {n}" for doc, n, where in cited if n not in numbers[doc])
    assert not missing, missing


def test_every_readme_section_exists():
    heads = set(_headings(REPO / "README.md"))
    cited = {(m.group(1), p.relative_to(REPO)) for p, t in _sources() for m in README_SECTION.finditer(_flat(t))}
    assert cited  # configs/config.py name README sections by title
    missing = sorted(f"{where}: README, {title!r}" for title, where in cited if title not in heads)
    assert not missing, missing


def test_docs_index_lists_every_page():
    """docs/README.md names every Markdown page under docs/ (by a link, or by a glob pattern in
    backquotes), and every page it links exists."""
    index = (REPO / "docs" / "README.md").read_text(encoding="utf-8")
    linked = set(re.findall(r"\]\(([^)#]+\.md)\)", index))
    patterns = re.findall(r"`([^`]*\*[^`]*\.md)`", index)
    pages = sorted(p.relative_to(REPO / "docs").as_posix() for p in (REPO / "docs").rglob("*.md")
                   if p.name != "README.md")
    unlisted = [p for p in pages if p not in linked and not any(Path(p).match(g) for g in patterns)]
    assert not unlisted, unlisted
    broken = [ln for ln in linked if not (REPO / "docs" / ln).resolve().exists()]
    assert not broken, broken
