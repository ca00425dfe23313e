"""S-expression reader for PDDL that keeps the (line, column) of every token.

Positions are what make a PDDL error message useful, so every atom and every list carries
the place where it starts.  Names are kept as written; callers lowercase them for matching.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from tamp_mj.errors import PddlError

#: one token: a comment (skipped), a parenthesis, or a run of anything else
_TOKEN = re.compile(r";[^\n]*|[()]|[^\s();]+")


@dataclass(frozen=True, slots=True)
class Atom:
    """A symbol such as ``?x``, ``:action`` or ``Rob``, with its 1-based position."""

    text: str
    line: int
    col: int

    @property
    def low(self) -> str:
        return self.text.lower()


@dataclass(frozen=True, slots=True)
class SList:
    """A parenthesised list; ``line``/``col`` give its opening parenthesis."""

    items: tuple[Atom | SList, ...]
    line: int
    col: int

    def head(self) -> str | None:
        """The lowercase first symbol, or None when the list is empty or starts with a list."""
        if self.items and isinstance(self.items[0], Atom):
            return self.items[0].low
        return None


Expr = Atom | SList


def parse_sexprs(text: str, path: str | Path | None = None) -> list[SList]:
    """Read all top-level lists of ``text``; raise PddlError on unbalanced parentheses."""
    line_starts = [0]
    for m in re.finditer("\n", text):
        line_starts.append(m.end())
    line = 1
    stack: list[tuple[list[Expr], int, int]] = []
    top: list[SList] = []
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok[0] == ";":
            continue
        pos = m.start()
        while line < len(line_starts) and line_starts[line] <= pos:
            line += 1
        col = pos - line_starts[line - 1] + 1
        if tok == "(":
            stack.append(([], line, col))
        elif tok == ")":
            if not stack:
                raise PddlError(
                    "unbalanced parentheses: ')' without a matching '('",
                    path=path, line=line, column=col,
                )
            items, l0, c0 = stack.pop()
            node = SList(tuple(items), l0, c0)
            if stack:
                stack[-1][0].append(node)
            else:
                top.append(node)
        elif stack:
            stack[-1][0].append(Atom(tok, line, col))
        else:
            raise PddlError(
                f"unexpected symbol {tok!r} outside parentheses; expected '(define ...)'",
                path=path, line=line, column=col,
            )
    if stack:
        _, l0, c0 = stack[-1]
        raise PddlError(
            f"unbalanced parentheses: '(' is never closed ({len(stack)} missing ')')",
            path=path, line=l0, column=c0,
        )
    return top
