"""sotbench.evaluate against `sotbench eval` (the same results.json, the same report files)."""
import json
import os

import pytest

import sotbench
from conftest import TINY_VERSION, run_cli, tiny_config, write_json


@pytest.fixture(scope="module")
def predictions(binary, tiny_root, tmp_path_factory):
    d = tmp_path_factory.mktemp("eval")
    config = write_json(d / "config.json", tiny_config(tiny_root, [{"name": "kalman"}, {"name": "p2p-style"}]))
    run_cli(binary, "run", "--config", config, "--out", d / "run")
    return str(d / "run" / "predictions.jsonl")


def cli_eval(binary, tiny_root, predictions, out, *extra):
    run_cli(binary, "eval", "--dataroot", tiny_root, "--version", TINY_VERSION, "--split", "all", "--categories", "Car",
            "Pedestrian", "--predictions", predictions, "--out", out, *extra)
    return out


def test_results_and_report_files_are_the_command_s(binary, tiny_root, tiny, predictions, tmp_path):
    cli = cli_eval(binary, tiny_root, predictions, tmp_path / "cli", "--floors", "--range-edges", "10,30")
    ev = sotbench.evaluate(predictions, tiny, split="all", categories=["Car", "Pedestrian"], floors=True, range_edges=[10, 30])
    with open(cli / "results.json") as f:
        assert ev.results == json.load(f)
    with open(cli / "report.md") as f:
        assert ev.markdown() == f.read()
    written = ev.write_reports(tmp_path / "py")
    assert sorted(os.path.basename(p) for p in written) == sorted(os.listdir(cli))
    for name in os.listdir(cli):
        with open(cli / name, "rb") as a, open(tmp_path / "py" / name, "rb") as b:
            assert a.read() == b.read(), name
    # Written again over its own reports: replaced whole, as the command does.
    assert len(sotbench.write_reports(ev, tmp_path / "py", plots=False)) < len(written)
    with pytest.raises(TypeError):
        sotbench.write_reports(ev.results, tmp_path / "py")


def test_records_in_memory_score_like_the_file(tiny, predictions):
    with open(predictions) as f:
        records = [json.loads(line) for line in f]
    from_file = sotbench.evaluate(predictions, tiny, split="all", categories=["Car", "Pedestrian"]).results
    from_memory = sotbench.evaluate(records, tiny, split="all", categories=["Car", "Pedestrian"]).results
    assert from_memory["tables"] == from_file["tables"] and from_memory["drift"] == from_file["drift"]
    as_list = sotbench.evaluate([predictions], tiny, split="all", categories=["Car", "Pedestrian"]).results
    assert as_list == from_file


def test_rows(tiny, predictions):
    ev = sotbench.evaluate(predictions, tiny, split="all", categories=["Car", "Pedestrian"])
    rows = sotbench.rows(ev)
    labels = {r["label"] for r in rows}
    assert labels == {"kalman [cues-off]", "kalman [cues-on]", "p2p-style [cues-off]", "p2p-style [cues-on]"}
    assert {r["category"] for r in rows} == {"Car", "Pedestrian", "Mean"}
    main = ev.results["tables"][0]["rows"][0]["cells"]["Mean"]
    first = [r for r in rows if r["label"] == "kalman [cues-off]" and r["category"] == "Mean"][0]
    assert first["success"] == main["success"] and first["precision"] == main["precision"]
    assert sotbench.rows(ev.results, table=None) and len(sotbench.rows(ev, table=None)) > len(rows)
    with pytest.raises(TypeError):
        sotbench.rows([1, 2])


def test_bad_arguments(tiny, tiny_root, predictions, tmp_path):
    with pytest.raises(TypeError):
        sotbench.evaluate(None, tiny)
    with pytest.raises(TypeError):
        sotbench.evaluate(predictions, None)
    with pytest.raises(TypeError):
        sotbench.evaluate(42, tiny)
    with pytest.raises(ValueError):
        sotbench.evaluate([], tiny)
    with pytest.raises(TypeError, match="mixes"):
        sotbench.evaluate([predictions, {"a": 1}], tiny)
    with pytest.raises(sotbench.InputError, match="missing.jsonl"):
        sotbench.evaluate(str(tmp_path / "missing.jsonl"), tiny, split="all")
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"tracklet_token": "nope"}\n')
    with pytest.raises(sotbench.InputError, match="bad.jsonl"):
        sotbench.evaluate(str(bad), tiny, split="all")
    with pytest.raises(sotbench.InputError, match="records"):
        sotbench.evaluate([{"tracklet_token": "nope"}], tiny, split="all")
    # The evaluation settings' errors name this function's keywords (the selection's still the flags).
    for kwargs, text in (({"split": "nonsense"}, "--split"), ({"range_edges": [30, 10]}, "range_edges value 2: edges must increase"),
                         ({"overlap": "volume"}, "overlap"), ({"paper_table": "table9"}, "paper_table"),
                         ({"paper_names": {"kalman": "no such row"}}, "paper_names kalman"),
                         ({"static_threshold": 0.0}, "static_threshold: 0 is out of range"), ({"categories": ["Dog"]}, "--categories")):
        with pytest.raises(sotbench.InputError, match=text):
            sotbench.evaluate(predictions, tiny, **{"split": "all", **kwargs})
    with pytest.raises(ValueError):
        sotbench.evaluate(predictions, tiny, threads=-2)
    with pytest.raises(TypeError):
        sotbench.evaluate(predictions, tiny, range_edges="30")
    ev = sotbench.evaluate(predictions, tiny, split="all", categories=["Car", "Pedestrian"])
    with pytest.raises(sotbench.InputError, match="out"):
        ev.write_reports(tiny_root)  # inside the dataset
    stray = tmp_path / "stray"
    stray.mkdir()
    (stray / "mine.txt").write_text("keep me")
    with pytest.raises(sotbench.InputError):
        ev.write_reports(stray)
    assert (stray / "mine.txt").read_text() == "keep me"
    with pytest.raises(TypeError):
        ev.write_reports(None)
    with sotbench.Dataset(tiny_root, TINY_VERSION) as other:
        pass
    with pytest.raises(ValueError, match="closed"):
        sotbench.evaluate(predictions, other)
