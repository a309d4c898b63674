"""``sinew.Model``: the names and parameters of a model file."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List

from . import _sinew


@dataclass(frozen=True)
class Model:
    """A model as ``sinew`` compiles it (``docs/model-format.md``).

    Attributes:
        name: the model's ``name``.
        path: the model YAML file.
        joints: joint names, in the model's body order (fixed joints included).
        coordinates: generalized joint coordinate names (``<name>.q`` columns).
        muscles: muscle names, in model order.
        bones: flexible link names, in model order.
        joint_parameters: per joint, ``kind``, ``parent``, ``child``, ``axis``
            (unit vector in the joint frame) and ``limits`` [rad or m] or None.
        coordinate_parameters: per coordinate, ``joint``, ``default``,
            ``range`` [rad or m] or None, ``clamped``.
        muscle_parameters: per muscle, ``length_at_zero`` [m], ``joints`` it
            spans, and ``yaml``: its entry in the model file as written.
        bone_parameters: per bone, ``length`` [m], ``elements``,
            ``youngs_modulus`` [Pa], ``second_moment_of_area`` [m⁴],
            ``mass_per_length`` [kg/m], ``surface_distance`` [m], ``damping``
            [N s/m²], ``yield_strain`` [-] or None, ``bending_planes``, and
            ``yaml``: its entry in the model file as written.
        gravity: gravitational acceleration in the world frame [m/s²].
        content_hash: SHA-256 of the model YAML followed by its URDF.
    """

    name: str
    path: str
    joints: List[str]
    coordinates: List[str]
    muscles: List[str]
    bones: List[str]
    joint_parameters: Dict[str, Dict[str, Any]] = field(repr=False)
    coordinate_parameters: Dict[str, Dict[str, Any]] = field(repr=False)
    muscle_parameters: Dict[str, Dict[str, Any]] = field(repr=False)
    bone_parameters: Dict[str, Dict[str, Any]] = field(repr=False)
    gravity: List[float] = field(repr=False)
    content_hash: str = field(repr=False)

    @staticmethod
    def load(path: "str | os.PathLike[str]") -> "Model":
        """Load and check the model YAML at ``path`` (its URDF beside it).

        Raises:
            InputError: the file cannot be read or is not a valid model
                (the message names file, line, field, expected and found).
        """
        info = json.loads(_sinew.load_model(os.fspath(path)))

        def by_name(items: List[Dict[str, Any]]) -> Dict[str, Dict[str, Any]]:
            return {i["name"]: {k: v for k, v in i.items() if k != "name"} for i in items}

        return Model(
            name=info["name"],
            path=info["path"],
            joints=[j["name"] for j in info["joints"]],
            coordinates=[c["name"] for c in info["coordinates"]],
            muscles=[m["name"] for m in info["muscles"]],
            bones=[b["name"] for b in info["bones"]],
            joint_parameters=by_name(info["joints"]),
            coordinate_parameters=by_name(info["coordinates"]),
            muscle_parameters=by_name(info["muscles"]),
            bone_parameters=by_name(info["bones"]),
            gravity=info["gravity"],
            content_hash=info["content_hash"],
        )

    def muscle(self, name: str) -> Dict[str, Any]:
        """The parameters of muscle ``name`` (KeyError naming the muscles if unknown)."""
        return _get(self.muscle_parameters, name, "muscle")

    def bone(self, name: str) -> Dict[str, Any]:
        """The parameters of flexible link ``name`` (KeyError naming the bones if unknown)."""
        return _get(self.bone_parameters, name, "bone")


def _get(table: Dict[str, Dict[str, Any]], name: str, what: str) -> Dict[str, Any]:
    try:
        return table[name]
    except KeyError:
        raise KeyError(f"no {what} `{name}` (expected one of: {', '.join(table)})") from None
