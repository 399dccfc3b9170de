# One row of a query answer, a cell per column.
QueryCell[] cells
