"""The documentation that is generated must match the code it documents."""
import os

from fdem.scene import schema_markdown

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_scene_format_doc_matches_the_validator_schema():
    text = open(os.path.join(ROOT, "docs", "scene-format.md")).read()
    assert schema_markdown() in text, "regenerate docs/scene-format.md from fdem.scene.schema_markdown()"


def test_readme_gives_the_two_commands():
    text = open(os.path.join(ROOT, "README.md")).read()
    assert "make run" in text and "make test" in text
