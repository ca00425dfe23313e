"""Where the shipped assets and task configurations live (package data, so they work installed)."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
ASSETS_DIR = PACKAGE_DIR / "assets"
CONFIGS_DIR = PACKAGE_DIR / "configs"
KITCHEN_DIR = ASSETS_DIR / "tiago_kitchen"
KITCHEN_SCENE = KITCHEN_DIR / "scene.xml"
KITCHEN_CONFIGS = CONFIGS_DIR / "tiago_kitchen"
