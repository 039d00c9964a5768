"""The `c-headers` directive: the generated C library's reference, read from its headers at build time.

``.. c-headers:: ../generated/c/include/flapsym`` gives, for each header in that directory (relative to
the docs' source directory), a section with the header's opening comment and each declaration the
header makes (function, struct, constant, macro) with the comment the generator wrote for it. The
headers are the reference: reading them here keeps the page current with generated/ and needs no Doxygen
or libclang (neither is installed here). Declarations go through Sphinx's C domain, so each one has
an anchor and an index entry; the comments are shown as the generator laid them out.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles


@dataclass
class Declaration:
    kind: str  # "function", "type", "var", "macro" (a Sphinx C-domain directive) or "note" (a comment alone)
    name: str
    signature: str  # what the C domain is given: the declaration on one line
    comment: list[str] = field(default_factory=list)
    source: list[str] = field(default_factory=list)  # a struct type's definition as the header has it


@dataclass
class Header:
    name: str
    comment: list[str]
    declarations: list[Declaration]


def comment_lines(block: str) -> list[str]:
    """A /* ... */ comment's text: the markers and each line's leading " * " gone, its layout kept."""
    body = block.strip()[2:-2]
    lines = [re.sub(r"^\s*\* ?", "", line).rstrip() for line in body.splitlines()]
    lines[0] = lines[0].strip()
    while lines and not lines[-1].strip():
        lines.pop()
    return lines


COMMENT = re.compile(r"/\*.*?\*/", re.S)
TRAILING = re.compile(r"^(?P<code>.*?)\s*(?P<comment>/\*.*\*/)\s*$")


def read_header(name: str, text: str) -> Header:
    """A header's opening comment and its declarations at file level (inside the include guard, not in a
    further #if: real.h's two precisions define the same names)."""
    first = COMMENT.match(text.lstrip())
    opening = comment_lines(first.group(0)) if first else []
    rest = text.lstrip()[first.end():] if first else text
    declarations, pending, depth = [], None, 0
    lines = iter(rest.splitlines())
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("/*"):
            if pending is not None:  # a comment no declaration took: the header's own words
                declarations.append(Declaration("note", "", "", pending))
            block = line
            while "*/" not in block:
                block += "\n" + next(lines)
            pending = comment_lines(block)
            continue
        if stripped.startswith(("#if", "#ifdef", "#ifndef")):
            depth += 1
            continue
        if stripped.startswith("#endif"):
            depth -= 1
            continue
        if not stripped or depth != 1 or stripped.startswith(("#include", "#else", "extern \"C\"", "}")):
            continue
        found = _declaration(stripped, lines)
        if found is None:
            continue
        if found.kind == "macro" and found.name == f"FLAPSYM_{Path(name).stem.upper()}_H":
            continue  # the include guard
        if found.kind == "macro" and len(found.comment) == 1:  # no comment of its own: the one above, if any
            found.comment, pending = found.comment + (pending or []), None
        elif not found.comment:
            found.comment, pending = pending or [], None
        elif pending is not None:  # the macro has its own comment: the one above is about all of them
            declarations.append(Declaration("note", "", "", pending))
            pending = None
        declarations.append(found)
    if pending is not None:
        declarations.append(Declaration("note", "", "", pending))
    return Header(name, opening, declarations)


def _declaration(line: str, lines) -> Declaration | None:
    """The declaration that starts at `line` (taking its further lines from `lines`), or None."""
    code, comment = line, []
    trailing = TRAILING.match(line)
    if trailing:
        code, comment = trailing.group("code"), comment_lines(trailing.group("comment"))
    if code.startswith("#define "):  # the C domain takes a macro's name only: its definition leads its text
        name = code.split()[1]
        return Declaration("macro", name, name, [code, *comment])
    if code.startswith("typedef struct {"):
        source = [line]
        while not source[-1].startswith("}"):
            source.append(next(lines))
        name = source[-1].strip("}; ")
        return Declaration("type", name, name, source=source)
    while not code.rstrip().endswith(";"):
        code += " " + next(lines).strip()
    signature = " ".join(code.rstrip(";").split())
    if "(" in signature:
        return Declaration("function", signature.split("(")[0].split()[-1].lstrip("*"), signature, comment)
    if signature.startswith("extern "):
        signature = signature.removeprefix("extern ")
        return Declaration("var", re.split(r"[\s\[]", signature.split()[-1])[0], signature, comment)
    return None


def literal(lines: list[str], indent: str) -> list[str]:
    """A reST literal block of `lines` at `indent` (nothing in it is read as markup)."""
    return [f"{indent}::", ""] + [f"{indent}   {line}" if line.strip() else "" for line in lines] + [""]


def rest(header: Header) -> list[str]:
    title = f"flapsym/{header.name}"
    out = [title, "-" * len(title), ""] + literal(header.comment, "")
    for d in header.declarations:
        if d.kind == "note":
            out += literal(d.comment, "")
            continue
        out += [f".. c:{d.kind}:: {d.signature}", ""]
        if d.comment:
            out += literal(d.comment, "   ")
        if d.source:
            out += ["   .. code-block:: c", ""] + [f"      {line}" for line in d.source] + [""]
    return out


class CHeaders(SphinxDirective):
    """``.. c-headers:: DIR``: each header of DIR (sorted by name), as read_header reads it."""
    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        directory = (Path(self.env.srcdir) / self.arguments[0]).resolve()
        # the headers every other one includes (those including no flapsym header: status.h, real.h) first
        headers = sorted(directory.glob("*.h"), key=lambda p: ('#include "flapsym/' in p.read_text(), p.name))
        if not headers:
            raise self.error(f"c-headers: no header in {directory}")
        text = []
        for path in headers:
            self.env.note_dependency(str(path))  # a regenerated header rebuilds the page
            text += rest(read_header(path.name, path.read_text()))
        container = nodes.section()
        container.document = self.state.document
        nested_parse_with_titles(self.state, StringList(text, source=str(directory)), container)
        return container.children


def setup(app):
    app.add_directive("c-headers", CHeaders)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
