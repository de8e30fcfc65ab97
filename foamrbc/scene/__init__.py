"""The scene: what a researcher writes, its defaults and validation (:mod:`.schema`), and where
things are in it, in SI metres (:mod:`.layout`)."""

from .schema import SCHEMA, UM, Key, builtin_scenes, defaults, dump_scene, load_scene, resolve

__all__ = ["SCHEMA", "UM", "Key", "builtin_scenes", "defaults", "dump_scene", "load_scene", "resolve"]
