"""PDDL: the immutable syntax tree, a fast parser with line numbers, and a writer."""
