"""Landmarks of a ground task: facts (or disjunctions of facts) every plan makes true.

:mod:`~artiplan.search.landmarks.rhw` finds them as Richter, Helmert and Westphal's RHW
method does (back-chaining from the goal through the shared preconditions of the possible
first achievers, domain transition graphs and disjunctions over one predicate), with their
natural and greedy-necessary orderings; :mod:`~artiplan.search.landmarks.reasonable` adds
the approximate reasonable orderings of Hoffmann, Porteous and Sebastia. The landmark-count
heuristics that use them are in :mod:`artiplan.search.heuristics.lmcount`.
"""

from artiplan.search.landmarks.graph import Landmark, LandmarkGraph, Ordering, OrderingKind

__all__ = ["Landmark", "LandmarkGraph", "Ordering", "OrderingKind"]
