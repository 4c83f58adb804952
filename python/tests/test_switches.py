"""Every switch mode as a Python object: built as the deployed run builds it (the learned one from
an HLP file, the calibrated ones from tdswitch.calibrate or a user agent's calibration_from), and
deciding for the next episode from the episode's TD statistics and outcome."""
import pytest

import tdswitch

MODES = ["learned", "off", "on", "threshold", "oracle", "scaled-threshold", "cusum", "page-hinkley", "adwin",
         "success-threshold"]


@pytest.fixture(scope="module")
def calibrated(policies):
    llp = tdswitch.LLP("hallway", file=policies["hallway"][0])
    return tdswitch.calibrate(llp)


@pytest.mark.parametrize("mode", MODES)
def test_every_mode_decides(policies, calibrated, mode):
    if mode == "success-threshold":  # a calibration of greedy success 1: the level is 1 - switch.success_margin
        calibrated = tdswitch.calibration_from([tdswitch.TdSummary(0, 0.1, 9)] * 3, [tdswitch.TdSummary(0, 0.2, 9)] * 3, 1.0)
    switch = tdswitch.Switch(mode, hlp=policies["hallway"][1], calibration=calibrated)
    first = switch.first_decisions()
    assert set(first) == {"diana", "sharon"} and all(isinstance(d.learning_on, bool) for d in first.values())
    if mode == "on":
        assert all(d.learning_on for d in first.values())
    td = {a: tdswitch.TdSummary(0.0, 0.01, 100) for a in first}
    for e in range(1, 6):
        result = tdswitch.EpisodeResult(e, td, {a: d.learning_on for a, d in first.items()},
                                        dict.fromkeys(first, False), "timeout", 100, e == 3)
        first = switch.decide(result)
    if mode == "oracle":  # on for switch.oracle_span episodes after the change announced at episode 3
        assert all(d.learning_on for d in first.values()) is False
    if mode == "success-threshold":  # five failures in a row: below the calibrated level
        assert all(d.learning_on for d in first.values())


def test_user_agent_calibration(calibrated):
    greedy = [tdswitch.TdSummary(0.0, s, 50) for s in (0.1, 0.2, 0.3, 0.2)]
    learning = [tdswitch.TdSummary(0.0, s, 50) for s in (0.4, 0.5, 0.6, 0.5)]
    cal = tdswitch.calibration_from(greedy, learning, 0.75)
    assert cal.median_td_std == pytest.approx(0.2) and cal.greedy_success == 0.75
    switch = tdswitch.Switch("success-threshold", calibration=cal)
    assert set(switch.first_decisions()) == {"diana", "sharon"}
    with pytest.raises(ValueError, match="median TD std is 0"):
        tdswitch.calibration_from([tdswitch.TdSummary()] * 3, learning, 1.0)
    assert calibrated.episodes > 0 and calibrated.median_td_std > 0
