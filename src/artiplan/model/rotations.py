"""The rotation group of the cube: the 24 orientations a link can take at δ = 90° in 3D.

An orientation is an exact integer matrix with one ±1 per row and column and determinant
+1; its columns are the link's own axes in the table frame: x along the link (from its
upstream joint to its free end), z the normal of the link's top face (where its tag is),
y completing a right-handed frame. In the search core an orientation is its index in
:data:`CUBE_GROUP` (identity first); :data:`PRODUCT`, :data:`INVERSE` and :data:`TURNS`
make every group operation a table look-up (docs/explanation/spatial.md).
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass

from artiplan.errors import InputError

Matrix = tuple[tuple[int, int, int], tuple[int, int, int], tuple[int, int, int]]
Vector = tuple[int, int, int]

_AXES = "xyz"


def _matrix(rows: list[list[int]]) -> Matrix:
    r = rows
    return ((r[0][0], r[0][1], r[0][2]), (r[1][0], r[1][1], r[1][2]), (r[2][0], r[2][1], r[2][2]))


def _product(a: Matrix, b: Matrix) -> Matrix:
    return _matrix([[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)]
                    for i in range(3)])


def _determinant(m: Matrix) -> int:
    return (
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    )


def _axis_name(vector: Vector) -> str:
    """``px`` for +x, ``nz`` for −z."""
    axis = next(i for i in range(3) if vector[i])
    return ("p" if vector[axis] > 0 else "n") + _AXES[axis]


@dataclass(frozen=True, slots=True)
class CubeRotation:
    """A rotation of the cube as an integer matrix (rows of the table-frame coordinates)."""

    matrix: Matrix

    def __post_init__(self) -> None:
        m = self.matrix
        shape_ok = len(m) == 3 and all(len(row) == 3 for row in m)
        entries = [v for row in m for v in row] if shape_ok else []
        signed_permutation = (
            shape_ok
            and all(isinstance(v, int) and not isinstance(v, bool) and v in (-1, 0, 1)
                    for v in entries)
            and all(sum(abs(v) for v in row) == 1 for row in m)
            and all(sum(abs(m[i][j]) for i in range(3)) == 1 for j in range(3))
        )
        if not signed_permutation or _determinant(m) != 1:
            raise InputError(f"{m!r} is not a rotation of the cube (a signed permutation "
                             "matrix with determinant +1)")

    def column(self, j: int) -> Vector:
        """The image of basis vector ``j`` (0 = x, 1 = y, 2 = z)."""
        m = self.matrix
        return (m[0][j], m[1][j], m[2][j])

    @property
    def name(self) -> str:
        """``px-py`` for the identity: where the link's x and y axes point (z follows)."""
        return f"{_axis_name(self.column(0))}-{_axis_name(self.column(1))}"

    def __matmul__(self, other: CubeRotation) -> CubeRotation:
        return CubeRotation(_product(self.matrix, other.matrix))

    def transposed(self) -> CubeRotation:
        """The inverse rotation."""
        return CubeRotation(_matrix([list(self.column(j)) for j in range(3)]))


def _all_rotations() -> tuple[CubeRotation, ...]:
    found = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            matrix = _matrix([[signs[i] if j == perm[i] else 0 for j in range(3)]
                              for i in range(3)])
            if _determinant(matrix) == 1:
                found.append(CubeRotation(matrix))
    # Identity first, then by name, so that indices are stable and readable.
    identity = CubeRotation(((1, 0, 0), (0, 1, 0), (0, 0, 1)))
    return (identity, *sorted((r for r in found if r != identity), key=lambda r: r.name))


#: The 24 orientations; an orientation's index here is its value in the search core.
CUBE_GROUP: tuple[CubeRotation, ...] = _all_rotations()
IDENTITY = 0
_INDEX = {rotation: i for i, rotation in enumerate(CUBE_GROUP)}
_BY_NAME = {rotation.name: i for i, rotation in enumerate(CUBE_GROUP)}


def index_of(rotation: CubeRotation) -> int:
    """The index of ``rotation`` in :data:`CUBE_GROUP`."""
    return _INDEX[rotation]


def rotation_named(name: str) -> int:
    """The index of the orientation named ``name`` (``px-py`` …); else an InputError."""
    try:
        return _BY_NAME[name.strip().lower()]
    except KeyError:
        raise InputError(f"{name!r} is not an orientation name (e.g. px-py: where the link's "
                         "x and y axes point)") from None


def rotation_name(index: int) -> str:
    """The PDDL constant of orientation ``index``."""
    return CUBE_GROUP[index].name


#: PRODUCT[a][b] is the index of CUBE_GROUP[a] @ CUBE_GROUP[b] (apply b, then a).
PRODUCT: tuple[tuple[int, ...], ...] = tuple(
    tuple(_INDEX[a @ b] for b in CUBE_GROUP) for a in CUBE_GROUP
)
INVERSE: tuple[int, ...] = tuple(_INDEX[r.transposed()] for r in CUBE_GROUP)


class QuarterTurn(enum.Enum):
    """A turn by ±90° about the x, y or z axis of a frame (right-hand rule: ``plus`` is
    counter-clockwise seen from the axis' positive end)."""

    X_PLUS = "x-plus"
    X_MINUS = "x-minus"
    Y_PLUS = "y-plus"
    Y_MINUS = "y-minus"
    Z_PLUS = "z-plus"
    Z_MINUS = "z-minus"

    @property
    def axis(self) -> int:
        """0, 1 or 2 for x, y, z."""
        return _AXES.index(self.value[0])

    @property
    def sign(self) -> int:
        """+1 for ``plus``, −1 for ``minus``."""
        return 1 if self.value.endswith("plus") else -1

    @property
    def rotation(self) -> int:
        """The index of this turn's matrix in :data:`CUBE_GROUP`."""
        return TURNS[self]

    @property
    def inverse(self) -> QuarterTurn:
        """The turn about the same axis the other way."""
        return QuarterTurn(f"{self.value[0]}-{'minus' if self.sign > 0 else 'plus'}")

    @classmethod
    def parse(cls, text: str) -> QuarterTurn:
        """The turn named ``text`` (``x-plus`` …); else an InputError."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(t.value for t in cls)
            raise InputError(f"unknown quarter turn {text!r} (known: {known})") from None


def _turn_matrix(turn: QuarterTurn) -> CubeRotation:
    a, s = turn.axis, turn.sign
    b, c = (a + 1) % 3, (a + 2) % 3  # e_b -> s·e_c, e_c -> −s·e_b, e_a fixed
    rows = [[0, 0, 0] for _ in range(3)]
    rows[a][a] = 1
    rows[c][b] = s
    rows[b][c] = -s
    return CubeRotation(_matrix(rows))


TURNS: dict[QuarterTurn, int] = {t: _INDEX[_turn_matrix(t)] for t in QuarterTurn}


def conjugate(frame: int, turn: QuarterTurn) -> QuarterTurn:
    """The table-frame quarter turn that is ``turn`` about the axes of a link at ``frame``:
    F·Q·Fᵀ, again a quarter turn (the cube's axes go to axes)."""
    image = PRODUCT[PRODUCT[frame][turn.rotation]][INVERSE[frame]]
    return next(t for t in QuarterTurn if t.rotation == image)


def link_direction(index: int) -> Vector:
    """Where the link's own x axis points in the table frame (a signed unit vector)."""
    return CUBE_GROUP[index].column(0)
