"""The site's own Sphinx hooks (registered by docs/conf.py), importable without Sphinx running.

- Docstrings cite the documentation pages by their path in the repository, as comments do
  (``docs/design.md#conventions``, CONTRIBUTING.md). On the site such a citation becomes a link
  to the page and its heading (:func:`link_pages`, the ``gravpy-page`` role); an anchor that
  names no heading of the page is a build warning (an error under ``-W``).
- The API table's one-line summaries are the numpydoc summary, the docstring's first
  paragraph (:func:`summary`): autosummary's own stops at the first ". ", which cuts
  "The paper's setup: Table S1 and Sec. 3" after "Sec.".
- ``|`` outside inline literals is escaped (:func:`escape_bars`): docstrings write moduli as
  ``|Gamma|``, which reStructuredText would read as substitution references.
"""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path
from typing import Any, Callable

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent

_LITERAL = re.compile(r"(``.*?``)")
#: A documentation page cited by its repository path, optionally with a heading's anchor,
#: bare or as a whole inline literal.
_PAGE = re.compile(r"(?<![\w/.-])docs/([\w-]+)\.md(#[\w-]+)?(?![\w/.-])")
_WHOLE_LITERAL = re.compile(r"``(docs/[\w-]+\.md(?:#[\w-]+)?)``")
ROLE = "gravpy-page"
#: The builder of the running build (:func:`remember_builder`), which turns a page into a URI
#: relative to the page that links it.
_BUILD: dict[str, Any] = {}


def _load_anchor_rule() -> Callable[[Path], frozenset[str]]:
    # The one rule for heading anchors (GitHub's, which myst-parser's heading anchors follow)
    # lives in scripts/check_references.py, which checks every citation in the repository.
    spec = importlib.util.spec_from_file_location("check_references", ROOT / "scripts" / "check_references.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    anchors: Callable[[Path], frozenset[str]] = module.anchors
    return anchors


anchors = _load_anchor_rule()


def site_pages() -> frozenset[str]:
    """The Markdown pages of the site (``docs/NAME.md``), by name."""
    return frozenset(p.stem for p in DOCS.glob("*.md"))


def escape_bars(line: str) -> str:
    """Escape ``|`` outside inline literals, except in grid tables, line blocks and doctests."""
    stripped = line.strip()
    table_row = stripped.startswith("|") and stripped.endswith("|") and " | " in stripped
    if table_row or stripped.startswith(("| ", "+-", "+=", ">>>", "...")):
        return line
    parts = _LITERAL.split(line)
    return "".join(part if i % 2 else part.replace("|", "\\|") for i, part in enumerate(parts))


def link_pages(line: str, pages: frozenset[str]) -> str:
    """``docs/NAME.md[#anchor]`` (bare, or as a whole inline literal) as the ``gravpy-page``
    role, for the pages of the site; everything else, other literals included, as it is."""
    stripped = line.strip()
    if stripped.startswith((">>>", "...")):
        return line

    def role(m: "re.Match[str]") -> str:
        return f":{ROLE}:`{m.group(0).strip('`')}`" if m.group(1) in pages else m.group(0)

    out = []
    for i, part in enumerate(_LITERAL.split(line)):
        if i % 2:  # an inline literal: a link only when it is the whole of it
            whole = _WHOLE_LITERAL.fullmatch(part)
            out.append(_PAGE.sub(role, whole.group(1)) if whole else part)
        else:
            out.append(_PAGE.sub(role, part))
    return "".join(out)


def process_docstring(app: Any, what: str, name: str, obj: object, options: object,
                      lines: list[str]) -> None:
    """autodoc-process-docstring: bars escaped and pages linked, outside literal blocks."""
    pages = site_pages()
    literal = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        if literal and stripped and not line.startswith((" ", "\t")):
            literal = False
        if not literal:
            lines[i] = link_pages(escape_bars(line), pages)
        if stripped.endswith("::"):
            literal = True


def remember_builder(app: Any) -> None:
    """builder-inited: keep the builder for :func:`page_role` (``env.app`` is deprecated)."""
    _BUILD["builder"] = app.builder


def page_role(name: str, rawtext: str, text: str, lineno: int, inliner: Any,
              options: Any = None, content: Any = None) -> tuple[list[Any], list[Any]]:
    """``:gravpy-page:`docs/design.md#conventions```: a link to the page (and heading) of
    this site, shown as the path; a page or anchor that does not exist is a warning."""
    from docutils import nodes

    env = inliner.document.settings.env
    path, _, anchor = text.partition("#")
    page = Path(path).stem
    problems = []
    if not (DOCS / f"{page}.md").is_file():
        problems.append(inliner.reporter.warning(f"{text}: no such page of the site", line=lineno))
    elif anchor and anchor not in anchors(DOCS / f"{page}.md"):
        problems.append(inliner.reporter.warning(f"{text}: {path} has no heading #{anchor}", line=lineno))
    uri = _BUILD["builder"].get_relative_uri(env.docname, page) + (f"#{anchor}" if anchor else "")
    node = nodes.reference(rawtext, "", nodes.literal(text, text), refuri=uri, internal=True)
    return [node], problems


def summary(doc: list[str], document: Any = None) -> str:
    """The numpydoc summary of a docstring (its lines, as autodoc produced them): the first
    paragraph, on one line, without a trailing ``::``."""
    lines = [line.strip() for line in doc]
    while lines and not lines[0]:
        lines.pop(0)
    paragraph = lines[: lines.index("")] if "" in lines else lines
    text = " ".join(paragraph)
    return text[:-2].rstrip() + "." if text.endswith("::") else text
