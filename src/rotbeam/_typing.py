"""Type aliases shared by the public signatures."""

from __future__ import annotations

from typing import TypeAlias

import numpy as np

FloatOrArray: TypeAlias = "float | np.ndarray"
"""A float, or an array of floats that the function broadcasts elementwise."""
