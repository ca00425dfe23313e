"""PDDL parser: accepted inputs, type inference warning, and positioned errors."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from tamp_mj.errors import PddlError
from tamp_mj.task import Literal, PddlWarning, parse_domain, parse_problem

DATA = Path(__file__).resolve().parent / "data" / "pddl"
PAPER_DOMAIN = (DATA / "paper_domain.pddl").read_text()  # verbatim from the issue / paper
PAPER_PROBLEM = (DATA / "paper_problem.pddl").read_text()

TYPED = """; a comment (with parens
(define (domain Typed)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types truck car - vehicle vehicle place)
  (:constants Depot - place)
  (:predicates (at ?v - vehicle ?p - place) (free ?p - place))
  (:action DRIVE
    :parameters (?v - vehicle ?a ?b - place)
    :precondition (and (at ?v ?a) (not (= ?a ?b)) (not (free ?a)))
    :effect (and (at ?v ?b) (not (at ?v ?a)))))
"""


def domain_with(body: str) -> str:
    return "(define (domain d)\n (:predicates (p ?x) (q))\n" + body + ")"


def test_typed_domain_hierarchy_constants_and_case() -> None:
    d = parse_domain(TYPED)
    assert d.name == "Typed"
    assert d.types == {"truck": "vehicle", "car": "vehicle", "vehicle": "object",
                       "place": "object"}
    assert d.subtypes("vehicle") == {"vehicle", "truck", "car"}
    assert d.constants == {"Depot": "place"}
    act = d.actions["drive"]
    assert act.name == "DRIVE"
    assert act.parameters == (("?v", "vehicle"), ("?a", "place"), ("?b", "place"))
    assert Literal("=", ("?a", "?b"), False) in act.precondition
    assert Literal("free", ("?a",), False) in act.precondition
    assert act.delete == (Literal("at", ("?v", "?a"), False),)
    assert not d.warnings


def test_problem_objects_include_constants_and_keep_case() -> None:
    d = parse_domain(TYPED)
    p = parse_problem("(define (problem x) (:domain typed) (:objects T1 - truck Home - place)"
                      " (:init (AT t1 depot)) (:goal (and (at T1 home) (not (free home)))))", d)
    assert p.objects == {"Depot": "place", "T1": "truck", "Home": "place"}
    assert p.init == (("at", "t1", "depot"),)
    assert p.goal == (Literal("at", ("t1", "home")), Literal("free", ("home",), False))


def test_paper_domain_infers_types_with_warning() -> None:
    with pytest.warns(PddlWarning, match="inferred types robot location obstacle"):
        d = parse_domain(PAPER_DOMAIN)
    assert d.types_inferred
    assert d.types == {"robot": "object", "location": "object", "obstacle": "object"}
    assert len(d.warnings) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        p = parse_problem(PAPER_PROBLEM, d)
    assert p.objects == {"room1": "location", "room2": "location", "objA": "obstacle",
                         "Rob": "robot"}


def test_file_path_is_read_and_named_in_errors(tmp_path: Path) -> None:
    f = tmp_path / "bad.pddl"
    f.write_text("(define (domain d)\n  (:predicates (p))\n")
    with pytest.raises(PddlError) as exc:
        parse_domain(f)
    assert (exc.value.path, exc.value.line, exc.value.column) == (str(f), 1, 1)
    assert str(exc.value).startswith(f"{f}:1:1: unbalanced parentheses")


@pytest.mark.parametrize(
    ("text", "line", "column", "fragment"),
    [
        ("(define (domain d)\n (:predicates (p)))\n)", 3, 1, "')' without a matching '('"),
        (domain_with(" (:action a :parameters (?x) :precondition (r ?x) :effect (q))"), 3, 45,
         "unknown predicate 'r'; declared predicates: p q"),
        (domain_with(" (:action a :parameters (?x)\n  :precondition (p ?x ?x) :effect (q))"), 4,
         17, "wrong number of arguments for 'p': expected 1 (p ?x), got 2"),
        (domain_with(" (:action a :parameters (?x) :precondition (p ?y) :effect (q))"), 3, 47,
         "unknown variable ?y"),
        (domain_with(" (:action a :parameters (?x) :precondition (p k) :effect (q))"), 3, 47,
         "undeclared object 'k'"),
        ("(define (domain d)\n (:requirements :strips :conditional-effects))", 2, 25,
         "unsupported requirement :conditional-effects; expected one of :equality"),
        ("(define (domain d)\n (:functions (fuel)))", 2, 2, "numeric fluents (:functions)"),
        (domain_with(" (:action a :parameters (?x) :precondition (p ?x)\n"
                     "  :effect (when (p ?x) (q)))"), 4, 11, "conditional effects (when)"),
        (domain_with(" (:action a :parameters (?x) :precondition (or (p ?x) (q)) :effect (q))"),
         3, 44, "disjunctive preconditions (or)"),
        ("(define (domain d) (:types a) (:predicates (p ?x - b)))", 1, 52, "unknown type 'b'"),
    ],
)
def test_domain_errors_have_positions(text: str, line: int, column: int, fragment: str) -> None:
    with pytest.raises(PddlError) as exc:
        parse_domain(text, path="d.pddl")
    err = exc.value
    assert fragment in err.message
    assert (err.path, err.line, err.column) == ("d.pddl", line, column)


def test_unclosed_paren_points_at_the_innermost_open_one() -> None:
    with pytest.raises(PddlError) as exc:
        parse_domain("(define (domain d)\n  (:predicates (p)\n")
    assert (exc.value.line, exc.value.column) == (2, 3)
    assert "never closed (2 missing ')')" in exc.value.message


@pytest.mark.parametrize(
    ("text", "line", "column", "fragment"),
    [
        ("(define (problem x) (:domain d) (:objects a)\n (:init (p b)) (:goal (q)))", 2, 12,
         "undeclared object 'b'"),
        ("(define (problem x) (:domain d) (:objects a)\n (:init (p a a)) (:goal (q)))", 2, 9,
         "wrong number of arguments for 'p': expected 1"),
        ("(define (problem x) (:domain d) (:objects a)\n (:init) (:goal (and (r a))))", 2, 23,
         "unknown predicate 'r'"),
        ("(define (problem x) (:domain d) (:objects a)\n (:init (= (f) 1)) (:goal (q)))", 2, 9,
         "numeric fluents in :init"),
        ("(define (problem x) (:domain d) (:objects a)\n (:init (p a)))", 1, 1,
         "missing (:goal ...)"),
    ],
)
def test_problem_errors_have_positions(text: str, line: int, column: int, fragment: str) -> None:
    d = parse_domain(domain_with(""))
    with pytest.raises(PddlError) as exc:
        parse_problem(text, d)
    assert fragment in exc.value.message
    assert (exc.value.line, exc.value.column) == (line, column)
