"""The loading options of every command with disk parameters (cli/loading.py)."""

from __future__ import annotations

import json

import pytest

from rollslip_analytic import DiskParams
from rollslip_analytic.cli import common
from rollslip_analytic.cli.main import build_parser, main

from cli_helpers import one_line_fault


def _params(argv):
    args = build_parser().parse_args(["simulate", *argv])
    return common.params_from_args(args)


def test_options_build_the_loading_fields():
    p = _params(["--F-mean", "0.0005", "--harmonic", "3", "0.0007", "0.4",
                 "--harmonic", "2", "0.001", "-1.1", "--N-mean", "9",
                 "--normal-harmonic", "2", "1.5", "0.3"])
    assert p == DiskParams.thesis(F_mean=0.0005, harmonics=[(2, 0.001, -1.1), (3, 0.0007, 0.4)],
                                  N_mean=9.0, normal_harmonics=[(2, 1.5, 0.3)])
    assert _params([]) == DiskParams.thesis()        # unset: the single-harmonic model


def test_a_load_file_in_json_or_toml(tmp_path):
    data = {"F_mean": 0.0005, "harmonics": [[2, 0.001, 0.3]], "N_mean": 9.5,
            "normal_harmonics": [[1, 0.5, 0.0], [2, 1.0, 0.25]]}
    js = tmp_path / "gait.json"
    js.write_text(json.dumps(data))
    toml = tmp_path / "gait.toml"
    toml.write_text("F_mean = 0.0005\nharmonics = [[2, 0.001, 0.3]]\nN_mean = 9.5\n"
                    "normal_harmonics = [[1, 0.5, 0.0], [2, 1.0, 0.25]]\n")
    expect = DiskParams.thesis(**data)
    assert _params(["--load", str(js)]) == expect
    assert _params(["--load", str(toml)]) == expect


@pytest.mark.parametrize("content, argv, words", [
    ('{"F_mean": 1e-4}', ["--F-mean", "2e-4"], "F_mean is given both in --load"),
    ('{"harmonix": []}', [], "unknown field(s) harmonix"),
    ('[1, 2]', [], "expected an object of loading fields, got list"),
    ('{"harmonics": [[2, 1e-3]]}', [], "harmonics[0] must be a triple"),
    ('{"N_mean": 1.0, "normal_harmonics": [[2, 2.0, 0]]}', [], "N(t) = N_mean + sum_j B_j"),
    ('{"F": 0.001}', ["--F", "0.002"], "F is given both in --load"),
    ('{oops', [], "not valid JSON"),
])
def test_a_bad_load_is_one_line_and_exit_code_2(tmp_path, capsys, content, argv, words):
    f = tmp_path / "bad.json"
    f.write_text(content)
    assert main(["simulate", "--periods", "1", "--load", str(f), *argv]) == 2
    one_line_fault(capsys, "simulate", words)


def test_a_load_file_may_set_F_for_a_first_harmonic_in_its_place(tmp_path):
    f = tmp_path / "j1.json"
    f.write_text('{"F": 0.0, "harmonics": [[1, 0.003, 0.5]]}')
    assert _params(["--load", str(f)]) == DiskParams.thesis(F=0.0, harmonics=[(1, 0.003, 0.5)])
    g = tmp_path / "mean.json"
    g.write_text('{"F_mean": 0.001}')
    assert _params(["--load", str(g)]).F == DiskParams.thesis().F      # the default F stays


def test_a_harmonic_number_that_is_not_an_integer(capsys):
    assert main(["simulate", "--periods", "1", "--harmonic", "2.5", "0.001", "0"]) == 2
    one_line_fault(capsys, "simulate", "harmonic number J must be an integer, got 2.5")


def test_simulate_prints_the_loading(capsys):
    assert main(["simulate", "--periods", "3", "--F-mean", "0.0002", "--N-mean", "9"]) == 0
    out = capsys.readouterr().out
    assert "shear preload F_mean=0.0002 N" in out and "normal load N(t) = 9 N" in out
