"""tether_env.extras.require: a missing optional package is one line naming the extra."""

from __future__ import annotations

import sys

import pytest

from tether_env.errors import TetherEnvError
from tether_env.extras import MissingExtraError, require


def hide(monkeypatch, *modules: str) -> None:
    """Make `import MODULE` fail with ModuleNotFoundError, as if it were not installed."""
    for name in modules:
        monkeypatch.setitem(sys.modules, name, None)


def test_require_returns_the_module():
    import json

    assert require("json", "dev", "a test") is json


def test_missing_module_names_feature_package_and_extra(monkeypatch):
    hide(monkeypatch, "capytaine")
    with pytest.raises(MissingExtraError) as info:
        require("capytaine", "bem", "building a BEM database")
    assert str(info.value) == ("building a BEM database needs Capytaine: "
                               "pip install 'tether_env[bem]'")
    assert isinstance(info.value, TetherEnvError) and isinstance(info.value, ImportError)


def test_installed_but_broken_module_says_what_failed(tmp_path, monkeypatch):
    (tmp_path / "brokenpkg_for_extras").mkdir()
    (tmp_path / "brokenpkg_for_extras" / "__init__.py").write_text(
        "import no_such_dependency_of_brokenpkg\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(MissingExtraError) as info:
        require("brokenpkg_for_extras", "moordyn", "a feature")
    message = str(info.value)
    assert "pip install 'tether_env[moordyn]'" in message
    assert "no_such_dependency_of_brokenpkg" in message and "\n" not in message


def test_unknown_extra_is_a_programming_error():
    with pytest.raises(ValueError, match="unknown extra 'gpu'"):
        require("json", "gpu", "a test")


def test_hydro_build_without_capytaine_exits_2_naming_bem(monkeypatch, capsys, tmp_path):
    from tether_env.cli.main import main

    hide(monkeypatch, "capytaine")
    out = tmp_path / "db.nc"
    assert main(["hydro", "build", "spm", "--output", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == ("tether-env: error: tether-env hydro build needs Capytaine: "
                   "pip install 'tether_env[bem]'\n")
    assert not out.exists()


@pytest.mark.parametrize("command", ["train", "run"])
def test_training_without_sb3_exits_2_naming_train(command, monkeypatch, capsys, tmp_path):
    from agents.cli import main

    hide(monkeypatch, "stable_baselines3")
    out = tmp_path / "out"
    assert main([command, "spm_damper", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"tether-agents {command} needs stable-baselines3" in err
    assert "pip install 'tether_env[train]'" in err
    assert not out.exists()


def test_benchmark_of_a_model_without_sb3_exits_2(monkeypatch, capsys, tmp_path):
    from agents.cli import main

    hide(monkeypatch, "stable_baselines3")
    model = tmp_path / "model.zip"
    model.write_bytes(b"")
    assert main(["benchmark", "spm_damper", "--out", str(tmp_path / "b"),
                 "--model", str(model)]) == 2
    assert "needs stable-baselines3: pip install 'tether_env[train]'" in capsys.readouterr().err


def test_moordyn_check_without_moordyn_names_the_extra(monkeypatch):
    from tether_env.config.floater import load_floater
    from tether_env.experiments.moordyn_check import moordyn_imposed_line

    hide(monkeypatch, "moordyn")
    with pytest.raises(MissingExtraError, match=r"tether_env\[moordyn\]"):
        moordyn_imposed_line(load_floater("spm"), 6.0, 0.01, 0.01, 1.0)
