"""Plan validator on the lifted domain, independent of grounding and search.

It instantiates each step's schema afresh and checks types, preconditions (positive,
negative, equality) and finally the goal, so a grounding bug cannot hide a bad plan.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from tamp_mj.errors import PddlError
from tamp_mj.task.grounding import GroundAction
from tamp_mj.task.parser import Domain, Literal, Problem


@dataclass(frozen=True, slots=True)
class Validation:
    valid: bool
    message: str
    failed_step: int | None = None  # 0-based index of the first bad step


def validate_plan(domain: Domain, problem: Problem, plan: Sequence[GroundAction]) -> Validation:
    """Apply ``plan`` from the initial state; report the first failing step or the goal."""
    state = set(problem.init)
    objects = {o.lower(): t for o, t in problem.objects.items()}
    for i, step in enumerate(plan):
        schema = domain.actions.get(step.name.lower())
        if schema is None:
            return Validation(False, f"step {i + 1} {step}: unknown action", i)
        if len(step.args) != len(schema.parameters):
            return Validation(False, f"step {i + 1} {step}: expected {len(schema.parameters)} "
                              "arguments", i)
        binding: dict[str, str] = {}
        for (var, typ), arg in zip(schema.parameters, step.args, strict=True):
            a = arg.lower()
            if a not in objects:
                return Validation(False, f"step {i + 1} {step}: unknown object {arg}", i)
            if objects[a] not in domain.subtypes(typ):
                return Validation(False, f"step {i + 1} {step}: {arg} is not a {typ}", i)
            binding[var] = a

        def inst(lit: Literal, binding: dict[str, str] = binding) -> tuple[str, ...]:
            return (lit.predicate, *(binding.get(a, a) for a in lit.args))

        for lit in schema.precondition:
            atom = inst(lit)
            holds = atom[1] == atom[2] if lit.predicate == "=" else atom in state
            if holds != lit.positive:
                return Validation(False, f"step {i + 1} {step}: precondition {lit} is false", i)
        dels = {inst(lit) for lit in schema.delete}
        adds = {inst(lit) for lit in schema.add}
        state = (state - dels) | adds
    for lit in problem.goal:
        atom = (lit.predicate, *lit.args)
        holds = atom[1] == atom[2] if lit.predicate == "=" else atom in state
        if holds != lit.positive:
            return Validation(False, f"goal {lit} is not reached")
    return Validation(True, f"valid plan of {len(plan)} steps")


_STEP = re.compile(r"\(([^()]*)\)")


def parse_plan(text: str, path: str | None = None) -> list[GroundAction]:
    """Read an IPC plan file: one ``(action arg...)`` per line; ``;`` comments, ``N:`` ok."""
    plan = []
    for lineno, line in enumerate(text.splitlines(), 1):
        body = line.split(";", 1)[0].strip()
        if not body:
            continue
        m = _STEP.search(body)
        if m is None or not m.group(1).split():
            raise PddlError("expected a plan step '(action arg ...)'", path=path, line=lineno,
                            column=1)
        name, *args = m.group(1).split()
        plan.append(GroundAction(name, tuple(args)))
    return plan
