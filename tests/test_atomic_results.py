"""Result files (PNG figures, NetCDF databases) are written atomically: a failed write
leaves the previous file as it was and no temporary file behind."""

import pytest

from tether_env.config.floater import load_floater
from tether_env.errors import TetherEnvError
from tether_env.experiments.plots import pyplot, save_figure
from tether_env.hydro import database


def _figure():
    fig, ax = pyplot().subplots()
    ax.plot([0, 1], [1, 0])
    return fig


def test_save_figure_writes_a_png_and_no_temporary(tmp_path):
    path = save_figure(_figure(), tmp_path / "a.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]


def test_failed_figure_write_keeps_the_previous_file(tmp_path, monkeypatch):
    path = tmp_path / "a.png"
    path.write_bytes(b"previous")
    fig = _figure()

    def broken(target, **kwargs):
        with open(target, "wb") as f:
            f.write(b"half a png")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(fig, "savefig", broken)
    with pytest.raises(TetherEnvError, match="No space left"):
        save_figure(fig, path)
    assert path.read_bytes() == b"previous"
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]


def test_a_directory_is_not_overwritten_by_a_plot(tmp_path):
    with pytest.raises(TetherEnvError, match="cannot write"):
        save_figure(_figure(), tmp_path)
    assert tmp_path.is_dir() and list(tmp_path.iterdir()) == []


def test_failed_database_write_keeps_the_previous_file(tmp_path, monkeypatch):
    db = database.load_for(load_floater("spm"))
    path = tmp_path / "spm.nc"
    database.save(db, path)
    before = path.read_bytes()
    assert database.load(path).floater == db.floater

    def broken(target, *args, **kwargs):
        with open(target, "wb") as f:
            f.write(b"half a database")
        raise OSError(28, "No space left on device")

    class Dataset:
        to_netcdf = staticmethod(broken)

    monkeypatch.setattr(database, "to_dataset", lambda db: Dataset())
    with pytest.raises(TetherEnvError, match="No space left"):
        database.save(db, path)
    assert path.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["spm.nc"]
