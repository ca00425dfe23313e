"""Grounding by relaxed reachability (semi-naive forward chaining over the lifted schemas).

Only actions whose positive preconditions are all reachable when delete effects are ignored
are ever instantiated, so the large cross products of naive grounding never appear.  Each
fact, when first reached, triggers joins of the schemas' other preconditions against the
facts reached before it; an action is therefore built once, when its last precondition
arrives.  Negative preconditions on fluents are ignored here (the relaxation) and kept on
the ground action; equality and negated static atoms are decided here.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass

from tamp_mj.task.parser import ActionSchema, Domain, Literal, Problem

Fact = tuple[str, ...]  # (predicate, arg, ...) all lowercase


@dataclass(frozen=True, slots=True)
class GroundAction:
    """One instantiated action. Names keep the input case; ``key`` is for matching."""

    name: str
    args: tuple[str, ...]

    @property
    def key(self) -> tuple[str, ...]:
        return (self.name.lower(), *(a.lower() for a in self.args))

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"


@dataclass(frozen=True, slots=True)
class GroundOp:
    """A ground action with its atoms (before interning)."""

    action: GroundAction
    pre: tuple[Fact, ...]
    neg_pre: tuple[Fact, ...]
    add: tuple[Fact, ...]
    delete: tuple[Fact, ...]


@dataclass(frozen=True, slots=True)
class Grounding:
    ops: list[GroundOp]
    reached: dict[Fact, None]  # reachable facts (ignoring negative preconditions), in order
    init: frozenset[Fact]
    goal_pos: tuple[Fact, ...]
    goal_neg: tuple[Fact, ...]
    static_predicates: frozenset[str]


def static_predicates(domain: Domain) -> frozenset[str]:
    """Predicates no action changes: their truth is fixed by the initial state."""
    changed = {lit.predicate for a in domain.actions.values() for lit in (*a.add, *a.delete)}
    return frozenset(p for p in domain.predicates if p not in changed)


class _Schema:
    """A schema compiled for joining: variable slots, type filters, trigger join plans."""

    def __init__(self, schema: ActionSchema, members: Callable[[str], frozenset[str]],
                 static: frozenset[str]) -> None:
        self.schema = schema
        self.vars = [v for v, _ in schema.parameters]
        self.slot = {v: i for i, v in enumerate(self.vars)}
        self.allowed = [members(t) for _, t in schema.parameters]
        self.pos = [lit for lit in schema.precondition if lit.positive and lit.predicate != "="]
        self.eq = [lit for lit in schema.precondition if lit.predicate == "="]
        self.neg_static = [lit for lit in schema.precondition
                           if not lit.positive and lit.predicate in static]
        self.neg_fluent = [lit for lit in schema.precondition
                           if not lit.positive and lit.predicate != "=" and
                           lit.predicate not in static]
        in_pos = {a for lit in self.pos for a in lit.args}
        self.free = [i for i, v in enumerate(self.vars) if v not in in_pos]
        # per trigger atom: the other atoms in join order with their bound positions
        self.plans: list[list[tuple[Literal, tuple[int, ...]]]] = []
        for i, trig in enumerate(self.pos):
            bound = {a for a in trig.args if a.startswith("?")}
            rest = [lit for j, lit in enumerate(self.pos) if j != i]
            plan: list[tuple[Literal, tuple[int, ...]]] = []
            while rest:
                def score(lit: Literal, bound: set[str] = bound) -> tuple[int, int]:
                    nb = sum(1 for a in lit.args if a in bound or not a.startswith("?"))
                    return (nb == len(lit.args), nb)
                best = max(rest, key=score)
                rest.remove(best)
                plan.append((best, tuple(k for k, a in enumerate(best.args)
                                         if a in bound or not a.startswith("?"))))
                bound |= {a for a in best.args if a.startswith("?")}
            self.plans.append(plan)


def ground(domain: Domain, problem: Problem,
           deadline_check: Callable[[], None] | None = None) -> Grounding:
    """All relaxed-reachable ground actions of ``problem`` and the reachable facts."""
    static = static_predicates(domain)
    objects = [o.lower() for o in problem.objects]
    obj_type = {o.lower(): t for o, t in problem.objects.items()}
    case = {o.lower(): o for o in problem.objects}
    type_cache: dict[str, frozenset[str]] = {}

    def members(t: str) -> frozenset[str]:
        if t not in type_cache:
            sub = domain.subtypes(t)
            type_cache[t] = frozenset(o for o in objects if obj_type[o] in sub)
        return type_cache[t]

    init = frozenset(problem.init)
    static_true = frozenset(f for f in init if f[0] in static)
    schemas = [_Schema(a, members, static) for a in domain.actions.values()]
    # members() in object declaration order, for deterministic enumeration of free variables
    ordered = {t: [o for o in objects if o in members(t)] for s in schemas
               for _, t in s.schema.parameters}
    index: dict[tuple[str, tuple[int, ...]], dict[tuple[str, ...], list[tuple[str, ...]]]] = {}
    by_pred: dict[str, list[tuple[int, ...]]] = {}
    triggers: dict[str, list[tuple[_Schema, int, int]]] = {}
    for sid, s in enumerate(schemas):
        for i, lit in enumerate(s.pos):
            triggers.setdefault(lit.predicate, []).append((s, sid, i))
            for lit2, positions in s.plans[i]:
                if (lit2.predicate, positions) not in index:
                    index[(lit2.predicate, positions)] = {}
                    by_pred.setdefault(lit2.predicate, []).append(positions)

    reached: dict[Fact, None] = {}
    queue: deque[Fact] = deque()
    seen_ops: set[tuple[int, tuple[str, ...]]] = set()
    ops: list[GroundOp] = []

    def push(facts: Iterable[Fact]) -> None:
        for f in facts:
            if f not in reached:
                reached[f] = None
                queue.append(f)

    def emit(s: _Schema, sid: int, binding: list[str | None]) -> None:
        if s.free:
            _enumerate_free(s, sid, binding, 0)
        else:
            finish(s, sid, tuple(binding))  # type: ignore[arg-type]

    def _enumerate_free(s: _Schema, sid: int, binding: list[str | None], k: int) -> None:
        if k == len(s.free):
            finish(s, sid, tuple(binding))  # type: ignore[arg-type]
            return
        slot = s.free[k]
        for o in ordered[s.schema.parameters[slot][1]]:
            binding[slot] = o
            _enumerate_free(s, sid, binding, k + 1)
        binding[slot] = None

    def inst(s: _Schema, lit: Literal, args: tuple[str, ...]) -> Fact:
        return (lit.predicate, *(args[s.slot[a]] if a[0] == "?" else a for a in lit.args))

    def finish(s: _Schema, sid: int, args: tuple[str, ...]) -> None:
        key = (sid, args)
        if key in seen_ops:
            return
        seen_ops.add(key)
        for lit in s.eq:
            a, b = (args[s.slot[x]] if x[0] == "?" else x for x in lit.args)
            if (a == b) != lit.positive:
                return
        for lit in s.neg_static:
            if inst(s, lit, args) in static_true:
                return
        schema = s.schema
        op = GroundOp(
            GroundAction(schema.name, tuple(case[x] for x in args)),
            tuple(dict.fromkeys(inst(s, lit, args) for lit in s.pos)),
            tuple(dict.fromkeys(inst(s, lit, args) for lit in s.neg_fluent)),
            tuple(dict.fromkeys(inst(s, lit, args) for lit in schema.add)),
            tuple(dict.fromkeys(inst(s, lit, args) for lit in schema.delete)),
        )
        ops.append(op)
        push(op.add)

    def bind(s: _Schema, lit: Literal, fact_args: tuple[str, ...],
             binding: list[str | None]) -> list[int] | None:
        """Bind ``lit``'s unbound variables to ``fact_args``; return the slots set, or None."""
        newly: list[int] = []
        for a, v in zip(lit.args, fact_args, strict=True):
            if a[0] != "?":
                if a != v:
                    break
                continue
            slot = s.slot[a]
            cur = binding[slot]
            if cur is None:
                if v not in s.allowed[slot]:
                    break
                binding[slot] = v
                newly.append(slot)
            elif cur != v:
                break
        else:
            return newly
        for slot in newly:
            binding[slot] = None
        return None

    def join(s: _Schema, sid: int, plan: list[tuple[Literal, tuple[int, ...]]], k: int,
             binding: list[str | None]) -> None:
        if k == len(plan):
            emit(s, sid, binding)
            return
        lit, positions = plan[k]
        key = tuple(binding[s.slot[a]] if a[0] == "?" else a
                    for a in (lit.args[p] for p in positions))
        for cand in index[(lit.predicate, positions)].get(key, ()):  # type: ignore[arg-type]
            newly = bind(s, lit, cand, binding)
            if newly is None:
                continue
            join(s, sid, plan, k + 1, binding)
            for slot in newly:
                binding[slot] = None

    for sid, s in enumerate(schemas):
        if not s.pos:
            emit(s, sid, [None] * len(s.vars))
    push(problem.init)
    count = 0
    while queue:
        f = queue.popleft()
        pred, args = f[0], f[1:]
        for positions in by_pred.get(pred, ()):
            index[(pred, positions)].setdefault(tuple(args[p] for p in positions), []).append(
                args)
        for s, sid, i in triggers.get(pred, ()):
            binding: list[str | None] = [None] * len(s.vars)
            if bind(s, s.pos[i], args, binding) is not None:
                join(s, sid, s.plans[i], 0, binding)
        count += 1
        if deadline_check is not None and not count & 255:
            deadline_check()
    goal_pos = tuple(dict.fromkeys((g.predicate, *g.args) for g in problem.goal
                                   if g.positive and g.predicate != "="))
    goal_neg = tuple(dict.fromkeys((g.predicate, *g.args) for g in problem.goal
                                   if not g.positive and g.predicate != "="))
    return Grounding(ops, reached, init, goal_pos, goal_neg, static)
