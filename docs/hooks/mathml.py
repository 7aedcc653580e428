"""MkDocs hook: the TeX maths of every page becomes MathML when the site is built.

Two sources of maths reach the pages:

- the Markdown pages write ``\\(...\\)`` inline and ``$$...$$`` displayed;
- the docstrings (rendered by mkdocstrings) follow numpydoc and write Sphinx's
  ``:math:`...``` role and ``.. math::`` directive. A preprocessor rewrites these to the
  Markdown form before the inline patterns run.

``pymdownx.arithmatex`` (generic mode) then protects the TeX from Markdown and wraps it as
``<span class="arithmatex">\\(...\\)</span>`` or ``<div class="arithmatex">\\[...\\]</div>``,
and this hook converts each fragment with ``latex2mathml``. The built site needs no
JavaScript and no network: browsers render MathML natively (Chromium since 109, Firefox,
Safari). A fragment that cannot be converted is left as TeX and logged as a warning, which
fails ``mkdocs build --strict``.
"""

from __future__ import annotations

import html
import logging
import re
from typing import Any

from latex2mathml.converter import convert
from markdown import Extension, Markdown
from markdown.preprocessors import Preprocessor

log = logging.getLogger("mkdocs.hooks.mathml")

_FRAGMENT = re.compile(
    r'<(?P<tag>span|div) class="arithmatex">\s*'
    r"(?P<open>\\\(|\\\[)(?P<tex>.*?)(?:\\\)|\\\])\s*</(?P=tag)>",
    re.S,
)
_ROLE = re.compile(r":math:`([^`]+)`")
_DIRECTIVE = re.compile(r"^(?P<indent>\s*)\.\. math::\s*(?P<first>.*)$")


class _SphinxMath(Preprocessor):
    """``:math:`x``` -> ``\\(x\\)``; a ``.. math::`` block -> ``$$`` blocks."""

    def run(self, lines: list[str]) -> list[str]:
        out: list[str] = []
        i = 0
        while i < len(lines):
            match = _DIRECTIVE.match(lines[i])
            if match is None:
                out.append(_ROLE.sub(lambda m: rf"\({m[1]}\)", lines[i]))
                i += 1
                continue
            indent = len(match["indent"])
            tex = [match["first"]] if match["first"].strip() else []
            i += 1
            # the directive's body: the following lines indented deeper (blank lines inside)
            while i < len(lines) and (
                not lines[i].strip() or len(lines[i]) - len(lines[i].lstrip()) > indent
            ):
                if lines[i].strip() or tex:
                    tex.append(lines[i].strip())
                i += 1
            # one displayed equation per paragraph, as Sphinx does (a $$ block cannot
            # hold a blank line)
            pad = match["indent"]
            for equation in "\n".join(tex).split("\n\n"):
                if equation.strip():
                    out.extend(["", pad + "$$", *(pad + t for t in equation.splitlines())])
                    out.extend([pad + "$$", ""])
        return out


class _SphinxMathExtension(Extension):
    def extendMarkdown(self, md: Markdown) -> None:  # noqa: N802 (Python-Markdown's name)
        # after the fenced code blocks (25) are stashed, so code is never rewritten
        md.preprocessors.register(_SphinxMath(md), "rotbeam_sphinx_math", 20)


def on_config(config: Any, **kwargs: Any) -> Any:
    """Add the Sphinx-maths preprocessor (mkdocstrings shares this extension list)."""
    config.markdown_extensions.append(_SphinxMathExtension())
    return config


def _to_mathml(match: re.Match[str], page: str) -> str:
    tag = match["tag"]
    tex = html.unescape(match["tex"]).strip()
    display = "block" if match["open"] == "\\[" else "inline"
    try:
        mathml = convert(tex, display=display)
    except Exception as exc:  # latex2mathml raises several types; all mean "not converted"
        log.warning("%s: cannot convert TeX to MathML (%s): %s", page, exc, tex)
        return match[0]
    return f'<{tag} class="arithmatex">{mathml}</{tag}>'


def on_page_content(output: str, page: Any, **kwargs: Any) -> str:
    """Replace the page's arithmatex fragments by MathML."""
    return _FRAGMENT.sub(lambda m: _to_mathml(m, page.file.src_uri), output)
