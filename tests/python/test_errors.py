"""An error of the module is the command line's error: the same one-line message."""
import pytest

import sotbench
from conftest import TINY_VERSION, run_cli, tiny_config, write_json


def cli_message(binary, *args):
    r = run_cli(binary, *args, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("sotbench: error: "), line
    return line[len("sotbench: error: "):]


def test_messages_are_the_command_line_s(binary, tiny_root, tiny, tmp_path):
    cases = [
        (("tracklets", "--dataroot", tiny_root, "--version", TINY_VERSION, "--split", "nonsense"),
         lambda: tiny.tracklets(split="nonsense")),
        (("tracklets", "--dataroot", tiny_root, "--version", TINY_VERSION, "--categories", "Cat"),
         lambda: tiny.tracklets(categories=["Cat"])),
        (("tracklets", "--dataroot", str(tmp_path), "--version", "v1.0-none"),
         lambda: sotbench.Dataset(str(tmp_path), "v1.0-none")),
        (("eval", "--dataroot", tiny_root, "--version", TINY_VERSION, "--split", "all", "--predictions", str(tmp_path / "none.jsonl"),
          "--out", str(tmp_path / "e")),
         lambda: sotbench.evaluate(str(tmp_path / "none.jsonl"), tiny, split="all")),
    ]
    bad = write_json(tmp_path / "bad.json", {**tiny_config(tiny_root, [{"name": "kalman", "params": {"q": 1}}])})
    cases.append((("run", "--config", bad, "--out", str(tmp_path / "r")), lambda: sotbench.run(bad, out=str(tmp_path / "r"))))
    for args, call in cases:
        expected = cli_message(binary, *args)
        with pytest.raises(sotbench.InputError) as e:
            call()
        assert str(e.value) == expected
