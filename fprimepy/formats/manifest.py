"""The deployment manifest: which missions a generated deployment holds and which files are whose."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from fprimepy.errors import InputError, Location
from fprimepy.reading import YamlLoader, read_text

__all__ = ("MANIFEST", "Manifest", "MissionEntry")

MANIFEST = "fprimepy-deployment.yaml"


@dataclass
class MissionEntry:
    """One robot's mission in the deployment."""

    name: str
    title: str
    spec: str
    generated: list[str] = field(default_factory=list)
    user: list[str] = field(default_factory=list)
    sensors: list[str] = field(default_factory=list)


@dataclass
class Manifest:
    """``fprimepy-deployment.yaml``: the missions, in order, and the shared generated files."""

    missions: list[MissionEntry] = field(default_factory=list)
    shared: list[str] = field(default_factory=list)
    links: list[dict[str, Any]] = field(default_factory=list)
    autostart: float | None = None
    #: user code that ``clean`` kept and no mission lists any more (a later ``generate`` adopts it)
    kept_user_code: list[str] = field(default_factory=list)

    def mission(self, name: str) -> MissionEntry | None:
        return next((m for m in self.missions if m.name == name), None)

    @staticmethod
    def read(folder: Path) -> Manifest | None:
        """The folder's manifest; ``None`` if it has none.

        Raises:
            InputError: if the manifest is damaged.
        """
        path = folder / MANIFEST
        if not path.exists():
            return None
        try:
            data = yaml.load(read_text(path, what="manifest"), Loader=YamlLoader)
            missions = [MissionEntry(**m) for m in data.get("missions", [])]
            return Manifest(
                missions,
                list(data.get("shared", [])),
                list(data.get("links", [])),
                data.get("autostart"),
                list(data.get("kept_user_code", [])),
            )
        except (yaml.YAMLError, TypeError, AttributeError) as exc:
            raise InputError(f"damaged deployment manifest: {exc}", Location(str(path))) from None

    def to_yaml(self) -> str:
        data: dict[str, Any] = {
            "fprimepy_deployment": 1,
            "missions": [vars(m) for m in self.missions],
            "shared": self.shared,
            "links": self.links,
            "autostart": self.autostart,
        }
        if self.kept_user_code:
            data["kept_user_code"] = self.kept_user_code
        header = "# Written by `fprimepy generate`; lists what it generated. Do not edit.\n"
        return header + yaml.safe_dump(data, sort_keys=False)
