"""The one way to save and load a result's named signals: timeseries.csv written by
``to_csv`` and read back by ``from_csv`` gives the same names, columns and values (to the
9 significant digits the file keeps)."""

import numpy as np
import pytest

from cueing.errors import ConfigError
from cueing.runs import simulate
from cueing.runs.result import RunResult
from cueing.signals import NamedSignals


@pytest.fixture(scope="module")
def result():
    return simulate({"duration": 2.0, "aircraft": {"profile": "takeoff"}})


def test_a_run_round_trips_through_its_csv(result, tmp_path):
    path = tmp_path / "timeseries.csv"
    result.to_csv(path)
    back = RunResult.from_csv(path)
    assert back.columns() == result.columns()
    assert list(back.signals) == [s for s in result.signal_columns if s in result.signals]
    assert "tilt_rate" in back.signals and back.signal_columns["tilt_rate"] == ("theta", "phi")
    for name, values in result.signals.items():
        np.testing.assert_allclose(back[name], values, rtol=5e-9, atol=0)   # %.9g
    np.testing.assert_allclose(back.t, result.t, rtol=5e-9, atol=0)
    assert back["cmd_L3"].shape == (result.t.size,)
    np.testing.assert_array_equal(back["cmd_L3"], back["cmd_L"][:, 2])
    with open(path) as fh:                        # the file is what was written, unchanged
        first = fh.readline().strip()
    assert first == ",".join(result.columns())


def test_a_file_that_is_not_a_signal_table_is_refused(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n1,2\n")
    with pytest.raises(ConfigError, match=r"bad.csv.*expected a CSV whose first column is t"):
        NamedSignals.from_csv(bad, {})
    bad.write_text("t,a_x\n0,1\n1,oops\n")
    with pytest.raises(ConfigError, match=r"bad.csv.*expected numbers in every column"):
        NamedSignals.from_csv(bad, {})
    bad.write_text("t,a_x,a_y\n0,1\n1,3\n")
    with pytest.raises(ConfigError, match=r"bad.csv.*expected one value per column name, "
                                          r"found 2 values under 3 names"):
        NamedSignals.from_csv(bad, {})
    bad.write_text("t,a_x,a_y\n0,1,2\n1,3,4\n")
    got = NamedSignals.from_csv(bad, {})
    assert got.signal_columns == {"a": ("x", "y")}
    np.testing.assert_array_equal(got["a"], [[1, 2], [3, 4]])


def test_a_loop_record_is_named_signals_with_the_runs_names(tmp_path):
    """The loop's record and the run built from it are one type with one set of names: the
    record's signals are the run's, frame for frame, and its CSV reads back as a run's."""
    from cueing.motion.loop import LOOP_SIGNALS, RESERVED_SIGNALS
    from cueing.runs.result import SIGNAL_COLUMNS
    from cueing.runs.simulate import prepare

    assert set(RESERVED_SIGNALS) == set(SIGNAL_COLUMNS)
    assert all(SIGNAL_COLUMNS[name] == cols for name, cols in LOOP_SIGNALS.items())
    _, _, (t, f, w), loop, _ = prepare({"duration": 2.0, "aircraft": {"profile": "takeoff"}})
    record = loop.run(t, f, w)
    assert isinstance(record, NamedSignals)
    run = simulate({"duration": 2.0, "aircraft": {"profile": "takeoff"}})
    for name in (*LOOP_SIGNALS, *record.washout_signals):
        np.testing.assert_array_equal(record[name], run.signals[name], err_msg=name)
        assert record.signal_columns[name] == run.signal_columns[name]
    np.testing.assert_array_equal(record["cmd_z"], record["cmd"][:, 2])
    record.to_csv(tmp_path / "record.csv")
    back = RunResult.from_csv(tmp_path / "record.csv")
    assert back.columns() == record.columns()
    np.testing.assert_allclose(back["est"], record["est"], rtol=5e-9, atol=1e-15)


@pytest.mark.parametrize("name", ["cmd", "sim", "ac"])
def test_a_washout_signal_may_not_take_a_runs_name(name):
    from cueing.motion import LoopRecord

    with pytest.raises(ConfigError, match=f"washout signal '{name}': the name is the run's own"):
        LoopRecord.allocate(np.zeros(3), {name: ("a", "b")})
    assert "tilt" in LoopRecord.allocate(np.zeros(3), {"tilt": ("a", "b")})
