"""PDDL domain and problem parser: STRIPS with typing, negative preconditions, equality.

Tolerant like FF: requirement flags may be missing, names are case-insensitive, objects may
be declared as domain constants or problem objects, and typed parameters without a
``:types`` section (the TAMP paper's domain) are accepted by inferring the types — with a
:class:`PddlWarning` (emitted through :mod:`warnings` and kept in ``.warnings``), not an
error.  Everything outside that fragment raises :class:`~tamp_mj.errors.PddlError` with the
file, line and column of the offending symbol.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

from tamp_mj.errors import PddlError
from tamp_mj.task.lisp import Atom, Expr, SList, parse_sexprs

ROOT_TYPE = "object"
SUPPORTED_REQUIREMENTS = frozenset({":strips", ":typing", ":negative-preconditions", ":equality"})
#: requirements a PDDL file may declare that this planner does not implement
_KNOWN_UNSUPPORTED = frozenset({
    ":adl", ":conditional-effects", ":disjunctive-preconditions", ":existential-preconditions",
    ":universal-preconditions", ":quantified-preconditions", ":fluents", ":numeric-fluents",
    ":object-fluents", ":durative-actions", ":duration-inequalities", ":continuous-effects",
    ":derived-predicates", ":timed-initial-literals", ":preferences", ":constraints",
    ":action-costs",
})
_UNSUPPORTED_FORMS = {
    "or": "disjunctive preconditions", "imply": "disjunctive preconditions",
    "exists": "existential preconditions", "forall": "universal quantification",
    "when": "conditional effects", "increase": "numeric fluents", "decrease": "numeric fluents",
    "assign": "numeric fluents", "scale-up": "numeric fluents", "scale-down": "numeric fluents",
    "<": "numeric fluents", ">": "numeric fluents", "<=": "numeric fluents",
    ">=": "numeric fluents",
}


class PddlWarning(UserWarning):
    """Input the planner accepts but that is not strictly valid PDDL (e.g. inferred types)."""


@dataclass(frozen=True, slots=True)
class Literal:
    """A (possibly negated) atom; names lowercase, variables start with ``?``, ``=`` is equality."""

    predicate: str
    args: tuple[str, ...]
    positive: bool = True

    def __str__(self) -> str:
        atom = f"({' '.join((self.predicate, *self.args))})"
        return atom if self.positive else f"(not {atom})"


@dataclass(frozen=True, slots=True)
class Predicate:
    name: str
    parameters: tuple[tuple[str, str], ...]


@dataclass(frozen=True, slots=True)
class ActionSchema:
    """A lifted action. ``name`` keeps the input case; parameters are (``?var``, type) lowercase."""

    name: str
    parameters: tuple[tuple[str, str], ...]
    precondition: tuple[Literal, ...]
    add: tuple[Literal, ...]
    delete: tuple[Literal, ...]


@dataclass
class Domain:
    """A parsed domain. ``types`` maps each type to its parent (``object`` is the root)."""

    name: str
    requirements: frozenset[str]
    types: dict[str, str]
    constants: dict[str, str]
    predicates: dict[str, Predicate]
    actions: dict[str, ActionSchema]
    path: str | None = None
    types_inferred: bool = False
    warnings: list[str] = field(default_factory=list)

    def subtypes(self, type_name: str) -> frozenset[str]:
        """``type_name`` and all its descendants; ``(either a b)`` is the union of a and b."""
        if type_name.startswith("(either "):
            out: set[str] = set()
            for t in type_name[8:-1].split():
                out |= self.subtypes(t)
            return frozenset(out)
        if type_name == ROOT_TYPE:
            return frozenset(self.types) | {ROOT_TYPE}
        out = {type_name}
        for t in self.types:
            seen = t
            while seen in self.types and seen != ROOT_TYPE:
                seen = self.types[seen]
                if seen == type_name:
                    out.add(t)
                    break
        return frozenset(out)


@dataclass
class Problem:
    """A parsed problem. ``objects`` holds domain constants then problem objects (input case)."""

    name: str
    domain_name: str
    objects: dict[str, str]
    init: tuple[tuple[str, ...], ...]
    goal: tuple[Literal, ...]
    path: str | None = None
    warnings: list[str] = field(default_factory=list)


def _read(source: str | Path, path: str | Path | None) -> tuple[str, str | None]:
    """Accept a path or PDDL text; a string containing '(' is text."""
    if isinstance(source, Path) or "(" not in source:
        p = Path(source)
        try:
            return p.read_text(encoding="utf-8", errors="replace"), str(path or p)
        except OSError as exc:
            raise PddlError(f"cannot read PDDL file: {exc.strerror}", path=p) from None
    return source, str(path) if path is not None else None


class _Reader:
    """Shared helpers; one instance per file so errors know their path."""

    def __init__(self, path: str | None) -> None:
        self.path = path
        self.warnings: list[str] = []

    def error(self, msg: str, at: Expr) -> PddlError:
        return PddlError(msg, path=self.path, line=at.line, column=at.col)

    def warn(self, msg: str) -> None:
        self.warnings.append(msg)
        warnings.warn(PddlWarning(f"{self.path or '<input>'}: {msg}"), stacklevel=4)

    def atom(self, e: Expr, what: str) -> Atom:
        if not isinstance(e, Atom):
            raise self.error(f"expected {what}, got a list", e)
        return e

    def slist(self, e: Expr, what: str) -> SList:
        if not isinstance(e, SList):
            raise self.error(f"expected {what} in parentheses, got {e.text!r}", e)
        return e

    def define(self, top: list[SList], kind: str) -> tuple[str, SList]:
        if not top:
            raise PddlError(f"empty input; expected '(define ({kind} NAME) ...)'", path=self.path)
        d = top[0]
        if d.head() != "define" or len(d.items) < 2:
            raise self.error(f"expected '(define ({kind} NAME) ...)'", d)
        h = self.slist(d.items[1], f"({kind} NAME)")
        if h.head() != kind or len(h.items) != 2:
            raise self.error(f"expected '({kind} NAME)'", h)
        return self.atom(h.items[1], f"a {kind} name").text, d

    def typed_list(self, items: tuple[Expr, ...], variables: bool) -> list[tuple[Atom, str, Expr]]:
        """``a b - t c`` -> [(a, t), (b, t), (c, object)] with the node that named the type."""
        out: list[tuple[Atom, str, Expr]] = []
        pending: list[Atom] = []
        i = 0
        while i < len(items):
            e = items[i]
            if isinstance(e, Atom) and e.text == "-":
                if i + 1 >= len(items):
                    raise self.error("expected a type after '-'", e)
                t_node = items[i + 1]
                t = self.type_name(t_node)
                out.extend((p, t, t_node) for p in pending)
                pending = []
                i += 2
                continue
            a = self.atom(e, "a variable" if variables else "a name")
            if variables != a.text.startswith("?"):
                want = "a variable (?name)" if variables else "a name (not a ?variable)"
                raise self.error(f"expected {want}, got {a.text!r}", a)
            pending.append(a)
            i += 1
        out.extend((p, ROOT_TYPE, p) for p in pending)
        return out

    def type_name(self, e: Expr) -> str:
        if isinstance(e, Atom):
            return e.low
        if e.head() == "either" and len(e.items) > 1:
            return "(either " + " ".join(self.atom(x, "a type").low for x in e.items[1:]) + ")"
        raise self.error("expected a type name or (either TYPE...)", e)

    def requirements(self, sec: SList) -> frozenset[str]:
        reqs = set()
        for e in sec.items[1:]:
            r = self.atom(e, "a requirement").low
            if r not in SUPPORTED_REQUIREMENTS:
                kind = "unsupported" if r in _KNOWN_UNSUPPORTED else "unknown"
                raise self.error(
                    f"{kind} requirement {r}; expected one of "
                    + " ".join(sorted(SUPPORTED_REQUIREMENTS)), e)
            reqs.add(r)
        return frozenset(reqs)


class _DomainReader(_Reader):
    def __init__(self, path: str | None) -> None:
        super().__init__(path)
        self.types: dict[str, str] = {}
        self.declared_types = False
        self.used_types: dict[str, Expr] = {}
        self.constants: dict[str, str] = {}
        self.predicates: dict[str, Predicate] = {}

    def use_type(self, t: str, at: Expr) -> None:
        names = t[8:-1].split() if t.startswith("(either ") else [t]
        for n in names:
            if n != ROOT_TYPE:
                self.used_types.setdefault(n, at)

    def parse(self, text: str) -> Domain:
        name, d = self.define(parse_sexprs(text, self.path), "domain")
        reqs: frozenset[str] = frozenset()
        action_nodes: list[SList] = []
        for sec_e in d.items[2:]:
            sec = self.slist(sec_e, "a domain section such as (:action ...)")
            head = sec.head()
            if head == ":requirements":
                reqs = self.requirements(sec)
            elif head == ":types":
                self.declared_types = True
                for a, parent, node in self.typed_list(sec.items[1:], variables=False):
                    if a.low != ROOT_TYPE:
                        self.types[a.low] = parent
                    self.use_type(parent, node)
            elif head == ":constants":
                for a, t, node in self.typed_list(sec.items[1:], variables=False):
                    self.constants.setdefault(a.text, t)
                    self.use_type(t, node)
            elif head == ":predicates":
                for p_e in sec.items[1:]:
                    p = self.slist(p_e, "a predicate declaration")
                    pname = self.atom(p.items[0], "a predicate name") if p.items else None
                    if pname is None:
                        raise self.error("empty predicate declaration", p)
                    params = self.typed_list(p.items[1:], variables=True)
                    for _, t, node in params:
                        self.use_type(t, node)
                    self.predicates[pname.low] = Predicate(
                        pname.low, tuple((v.low, t) for v, t, _ in params))
            elif head == ":action":
                action_nodes.append(sec)
            elif head == ":functions":
                raise self.error("numeric fluents (:functions) are not supported; "
                                 "expected a STRIPS domain", sec)
            elif head in (":durative-action", ":derived", ":constraints"):
                raise self.error(f"{head} is not supported; expected STRIPS (:action ...)", sec)
            else:
                raise self.error(
                    f"unknown domain section {head!r}; expected :requirements, :types, "
                    ":constants, :predicates or :action", sec)
        actions: dict[str, ActionSchema] = {}
        for sec in action_nodes:
            act = self.action(sec)
            actions[act.name.lower()] = act
        inferred = self.check_types()
        return Domain(name, reqs, self.types, self.constants, self.predicates, actions,
                      self.path, inferred, self.warnings)

    def check_types(self) -> bool:
        unknown = [t for t in self.used_types if t not in self.types]
        if not unknown:
            return False
        if self.declared_types:
            t = unknown[0]
            raise self.error(f"unknown type {t!r}; declared types: "
                             + " ".join(sorted(self.types) or ["(none)"]), self.used_types[t])
        for t in unknown:
            self.types[t] = ROOT_TYPE
        self.warn("typed names but no (:types ...) section; inferred types "
                  + " ".join(unknown) + " as subtypes of object")
        return True

    def action(self, sec: SList) -> ActionSchema:
        if len(sec.items) < 2:
            raise self.error("expected an action name after :action", sec)
        name = self.atom(sec.items[1], "an action name")
        params: list[tuple[str, str]] = []
        pre: list[Literal] = []
        add: list[Literal] = []
        dele: list[Literal] = []
        items = sec.items[2:]
        if len(items) % 2:
            raise self.error("expected ':keyword value' pairs in the action", items[-1])
        for key_e, val in zip(items[::2], items[1::2], strict=True):
            key = self.atom(key_e, "an action keyword").low
            if key == ":parameters":
                for v, t, node in self.typed_list(self.slist(val, "a parameter list").items,
                                                  variables=True):
                    params.append((v.low, t))
                    self.use_type(t, node)
            elif key == ":precondition":
                self.condition(val, {p for p, _ in params}, pre, effect=False)
            elif key == ":effect":
                lits: list[Literal] = []
                self.condition(val, {p for p, _ in params}, lits, effect=True)
                for lit in lits:
                    (add if lit.positive else dele).append(lit)
            else:
                raise self.error(f"unknown action keyword {key!r}; expected :parameters, "
                                 ":precondition or :effect", key_e)
        return ActionSchema(name.text, tuple(params), tuple(pre), tuple(add), tuple(dele))

    def condition(self, e: Expr, variables: set[str], out: list[Literal], effect: bool) -> None:
        what = "effect" if effect else "precondition"
        s = self.slist(e, f"an {what}")
        head = s.head()
        if not s.items:
            return
        if head == "and":
            for x in s.items[1:]:
                self.condition(x, variables, out, effect)
        elif head == "not":
            if len(s.items) != 2:
                raise self.error("expected (not ATOM)", s)
            inner = self.slist(s.items[1], "an atom")
            out.append(self.literal(inner, variables, positive=False, effect=effect))
        elif head in _UNSUPPORTED_FORMS:
            raise self.error(f"{_UNSUPPORTED_FORMS[head]} ({head}) are not supported; expected "
                             f"a conjunction of atoms and negated atoms", s)
        else:
            out.append(self.literal(s, variables, positive=True, effect=effect))

    def literal(self, s: SList, variables: set[str], positive: bool, effect: bool) -> Literal:
        head_atom = self.atom(s.items[0], "a predicate name") if s.items else None
        if head_atom is None:
            raise self.error("empty atom", s)
        pred = head_atom.low
        if pred in _UNSUPPORTED_FORMS or pred in ("and", "not"):
            raise self.error(f"({pred} ...) is not allowed here; expected an atom", s)
        args = []
        for a_e in s.items[1:]:
            a = self.atom(a_e, "a variable or constant")
            if a.text.startswith("?"):
                if a.low not in variables:
                    raise self.error(f"unknown variable {a.text}; the action's parameters are "
                                     + (" ".join(sorted(variables)) or "(none)"), a)
                args.append(a.low)
            else:
                args.append(self.constant(a))
        if pred == "=":
            if effect:
                raise self.error("equality cannot be an effect", s)
            if len(args) != 2:
                raise self.error(f"(= ...) takes 2 arguments, got {len(args)}", s)
        else:
            check_atom(self, self.predicates, head_atom, len(args), s)
        return Literal(pred, tuple(args), positive)

    def constant(self, a: Atom) -> str:
        for c in self.constants:
            if c.lower() == a.low:
                return a.low
        raise self.error(f"undeclared object {a.text!r} (not a domain constant); declared "
                         "constants: " + (" ".join(self.constants) or "(none)"), a)


def check_atom(r: _Reader, predicates: dict[str, Predicate], head: Atom, n: int,
               at: SList) -> None:
    """Unknown predicate / wrong arity errors, shared by domain and problem."""
    p = predicates.get(head.low)
    if p is None:
        raise r.error(f"unknown predicate {head.text!r}; declared predicates: "
                      + (" ".join(sorted(predicates)) or "(none)"), head)
    if len(p.parameters) != n:
        sig = " ".join(v for v, _ in p.parameters)
        raise r.error(f"wrong number of arguments for {p.name!r}: expected "
                      f"{len(p.parameters)} ({p.name} {sig}), got {n}".replace(" )", ")"), at)


def parse_domain(source: str | Path, *, path: str | Path | None = None) -> Domain:
    """Parse a domain from a file path or PDDL text (``path`` names the text in errors)."""
    text, p = _read(source, path)
    return _DomainReader(p).parse(text)


def parse_problem(source: str | Path, domain: Domain, *, path: str | Path | None = None
                  ) -> Problem:
    """Parse a problem for ``domain``; objects may also be the domain's constants."""
    text, p = _read(source, path)
    r = _Reader(p)
    name, d = r.define(parse_sexprs(text, p), "problem")
    objects: dict[str, str] = dict(domain.constants)
    lower: dict[str, str] = {o.lower(): o for o in objects}
    domain_name = domain.name
    init: list[tuple[str, ...]] = []
    goal: list[Literal] = []
    init_node: SList | None = None
    goal_node: SList | None = None
    for sec_e in d.items[2:]:
        sec = r.slist(sec_e, "a problem section such as (:init ...)")
        head = sec.head()
        if head == ":domain":
            domain_name = r.atom(sec.items[1], "a domain name").text if len(sec.items) > 1 else ""
            if domain_name.lower() != domain.name.lower():
                r.warn(f"problem is for domain {domain_name!r}, but the domain is "
                       f"{domain.name!r}")
        elif head == ":requirements":
            r.requirements(sec)
        elif head == ":objects":
            for a, t, node in r.typed_list(sec.items[1:], variables=False):
                _check_object_type(r, domain, t, node)
                if a.low not in lower:
                    objects[a.text] = t
                    lower[a.low] = a.text
        elif head == ":init":
            init_node = sec
        elif head == ":goal":
            goal_node = sec
        elif head == ":metric":
            continue
        else:
            raise r.error(f"unknown problem section {head!r}; expected :domain, :objects, "
                          ":init or :goal", sec)
    if goal_node is None:
        raise r.error("missing (:goal ...); expected a goal condition", d)
    if init_node is not None:
        for e in init_node.items[1:]:
            s = r.slist(e, "an initial atom")
            if s.head() == "=":
                raise r.error("numeric fluents in :init are not supported; expected atoms", s)
            init.append(_ground_atom(r, domain, lower, s))
    _goal(r, domain, lower, goal_node.items[1:] if len(goal_node.items) > 1 else (), goal)
    return Problem(name, domain_name, objects, tuple(dict.fromkeys(init)), tuple(goal), p,
                   r.warnings)


def _check_object_type(r: _Reader, domain: Domain, t: str, node: Expr) -> None:
    for n in t[8:-1].split() if t.startswith("(either ") else [t]:
        if n == ROOT_TYPE or n in domain.types:
            continue
        if domain.types_inferred or not domain.types:
            domain.types[n] = ROOT_TYPE
            r.warn(f"object type {n!r} is not declared in the domain; inferred as a subtype "
                   "of object")
        else:
            raise r.error(f"unknown type {n!r}; declared types: " + " ".join(sorted(domain.types)),
                          node)


def _ground_atom(r: _Reader, domain: Domain, lower: dict[str, str], s: SList) -> tuple[str, ...]:
    head = r.atom(s.items[0], "a predicate name") if s.items else None
    if head is None:
        raise r.error("empty atom", s)
    args = []
    for a_e in s.items[1:]:
        a = r.atom(a_e, "an object name")
        if a.low not in lower:
            raise r.error(f"undeclared object {a.text!r}; expected one of the problem's objects "
                          "or the domain's constants", a)
        args.append(a.low)
    if head.low != "=":
        check_atom(r, domain.predicates, head, len(args), s)
    elif len(args) != 2:
        raise r.error(f"(= ...) takes 2 arguments, got {len(args)}", s)
    return (head.low, *args)


def _goal(r: _Reader, domain: Domain, lower: dict[str, str], items: tuple[Expr, ...],
          out: list[Literal]) -> None:
    for e in items:
        s = r.slist(e, "a goal condition")
        head = s.head()
        if head == "and":
            _goal(r, domain, lower, s.items[1:], out)
        elif head == "not":
            if len(s.items) != 2:
                raise r.error("expected (not ATOM)", s)
            atom = _ground_atom(r, domain, lower, r.slist(s.items[1], "an atom"))
            out.append(Literal(atom[0], atom[1:], False))
        elif head in _UNSUPPORTED_FORMS:
            raise r.error(f"{_UNSUPPORTED_FORMS[head]} ({head}) are not supported in goals; "
                          "expected a conjunction of atoms and negated atoms", s)
        else:
            atom = _ground_atom(r, domain, lower, s)
            out.append(Literal(atom[0], atom[1:], True))
