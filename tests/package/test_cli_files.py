#!/usr/bin/env python3
"""The files around the command: man pages (help2man), bash completion, the scene JSON Schema.

usage: test_cli_files.py BUILD_DIR SOURCE_DIR LINEWORK_BINARY MAN(0|1)

Each must agree with the command itself: the man pages carry every render option, the
completion offers the options `--help` lists and the values each option's help names, the
schema knows every render option and accepts every scene file in data/ and tests/ and the
README's example, while refusing a misspelt key.
"""
import json
import pathlib
import re
import subprocess
import sys
import unittest

BUILD, SOURCE, LINEWORK, MAN = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3], sys.argv[4] == "1"
COMPLETION = SOURCE / "apps" / "completion" / "linework.bash"
SCHEMA = SOURCE / "docs" / "scene.schema.json"


def help_text(*command):
    return subprocess.run([LINEWORK, *command, "--help"], capture_output=True, text=True, check=True).stdout


def long_options(text):
    return set(re.findall(r"(?<![\w-])--([a-z][a-z0-9-]*)", text))


def complete(*words):
    """What _linework offers for the command line `words` (the last one being completed)."""
    words = [LINEWORK, *words]
    script = (f"source {COMPLETION}\nCOMP_WORDS=({' '.join(repr(w) for w in words)})\n"
              f"COMP_CWORD={len(words) - 1}\n_linework\nprintf '%s\\n' \"${{COMPREPLY[@]}}\"\n")
    out = subprocess.run(["bash", "-c", script], capture_output=True, text=True, check=True).stdout
    return [w for w in out.split("\n") if w]


def strip_comments(text):
    """Scene files may hold // comments (Linework reads them); JSON Schema tools do not."""
    out, i, in_string = [], 0, False
    while i < len(text):
        c = text[i]
        if in_string:
            out.append(c)
            if c == "\\":
                out.append(text[i + 1])
                i += 2
                continue
            in_string = c != '"'
        elif c == '"':
            in_string = True
            out.append(c)
        elif text.startswith("//", i):
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


# Options of `render` that are for the command line only (not scene keys; see apps/batch.cpp).
COMMAND_LINE_ONLY = {"help", "scene", "turntable", "job", "jobs", "output-dir", "list-jobs", "confine", "quiet"}


class ManPages(unittest.TestCase):
    @unittest.skipUnless(MAN, "help2man was not found when configuring")
    def test_man_pages_carry_every_option(self):
        top = (BUILD / "apps" / "linework.1").read_text()
        render = (BUILD / "apps" / "linework-render.1").read_text()
        self.assertTrue(top.startswith(".\\\"") or top.startswith(".TH"), top[:80])
        self.assertIn(".TH LINEWORK", top)
        for command in ("render", "generate", "montage"):
            self.assertIn(command, top)
        man_options = long_options(re.sub(r"\\f[BIRP]", " ", render).replace("\\-", "-"))
        missing = long_options(help_text("render")) - man_options
        self.assertFalse(missing, f"render options missing from linework-render.1: {sorted(missing)}")


class Completion(unittest.TestCase):
    def test_commands_are_the_commands(self):
        listed = re.search(r'_linework_commands="([^"]*)"', COMPLETION.read_text()).group(1).split()
        top = help_text()
        for command in listed:
            if command in ("preview", "compare") and command not in top:
                continue  # built without the GL path
            self.assertRegex(top, rf"\n\s+{command}\s", command)
        self.assertEqual(complete("rend"), ["render"])

    def test_options_come_from_help(self):
        self.assertEqual(complete("render", "--sty"), ["--style"])
        self.assertIn("--focal-length", complete("render", "--foc"))
        self.assertEqual(set(complete("render", "--")), {"--" + o for o in long_options(help_text("render"))})

    def test_values_are_the_options_values(self):
        self.assertEqual(complete("render", "--style", "go"), ["gooch"])
        self.assertEqual(complete("render", "--lines", "contour,bo"), ["contour,border"])
        self.assertEqual(complete("render", "-o", "out.svg", "--format", "p"), ["png", "pdf"])
        self.assertEqual(complete("generate", "tor"), ["torus"])
        # Every value the script lists for a render option is named in that option's help.
        text = " ".join(help_text("render").split())
        for option, values in re.findall(r"\n\s+(--[a-z-]+)\) echo \"([^\"]*)\"", COMPLETION.read_text()):
            row = re.search(rf"{re.escape(option)} (TEXT|INT|UINT|FLOAT)", text)  # its own row, not a mention
            self.assertIsNotNone(row, option)
            described = text[row.start():row.start() + 700]
            for value in values.split():
                self.assertRegex(described, rf"(?<![\w-]){re.escape(value)}(?![\w])", f"{option} {value}")


class SceneSchema(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import jsonschema  # Debian's python3-jsonschema
        cls.schema = json.loads(SCHEMA.read_text())
        jsonschema.Draft7Validator.check_schema(cls.schema)
        cls.validator = jsonschema.Draft7Validator(cls.schema)

    def errors(self, scene):
        return [f"{e.json_path}: {e.message[:160]}" for e in self.validator.iter_errors(scene)]

    def test_every_scene_file_is_valid(self):
        files = [p for folder in ("data", "tests") for p in (SOURCE / folder).rglob("*.json")]
        self.assertTrue(files)
        for path in files:
            scene = json.loads(strip_comments(path.read_text()))
            self.assertEqual(self.errors(scene), [], path)
        readme = (SOURCE / "README.md").read_text()
        examples = [b for b in re.findall(r"```json\n(.*?)```", readme, re.S) if '"meshes"' in b]
        self.assertTrue(examples, "the README's scene example")
        for block in examples:
            self.assertEqual(self.errors(json.loads(strip_comments(block))), [])

    def test_every_render_option_is_a_key(self):
        options = self.schema["definitions"]["options"]["properties"]
        missing = long_options(help_text("render")) - COMMAND_LINE_ONLY - set(options)
        self.assertFalse(missing, f"render options missing from the schema: {sorted(missing)}")
        for name in options:
            self.assertIn(name, self.schema["properties"], "every option is a top-level key")

    def test_mistakes_are_refused(self):
        good = {"meshes": ["a.obj"], "cameras": [{"name": "hero", "azimuth": 20}], "outputs": ["{camera}.svg"]}
        self.assertEqual(self.errors(good), [])
        for bad in ({"meshes": ["a.obj"], "lines": [{"types": "contour", "colour": "#000000"}]},
                    {"meshes": ["a.obj"], "styel": "toon"},
                    {"meshes": ["a.obj"], "style": "watercolour"},
                    {"meshes": [{"translate": [0, 1, 0]}]},
                    {"cameras": [{"name": "a/b"}]},
                    {"size": "big"}):
            self.assertNotEqual(self.errors(bad), [], bad)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
