"""Figures: one style per model everywhere, no pyplot, readable layouts."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from matplotlib.colors import to_rgba

import rotbeam
from rotbeam.plots.style import MODEL_STYLES, line_key, model_style


def _check_model_lines(fig, models) -> int:
    """Every line labelled with a model name has that model's colour and dash."""
    from matplotlib.lines import Line2D

    seen = 0
    for ax in fig.axes:
        for line in ax.get_lines():
            assert isinstance(line, Line2D)
            name = str(line.get_label()).split(" ")[0].rstrip(",")
            if name in models:
                st = model_style(name)
                assert to_rgba(line.get_color()) == to_rgba(st.color), line.get_label()
                if line.get_linestyle() not in ("None", "none"):
                    assert line.get_linestyle() == st.linestyle, line.get_label()
                seen += 1
    return seen


def test_import_does_not_touch_the_users_backend():
    code = (
        "import matplotlib; matplotlib.use('pdf'); import sys\n"
        "import rotbeam.plots, rotbeam.plots.frequency, rotbeam.plots.cascade, "
        "rotbeam.plots.adjudicate, rotbeam.plots.response, rotbeam.plots.sweep, "
        "rotbeam.plots.simulation, rotbeam.studies.paper.plots\n"
        "from rotbeam.frequency.curves import frequency_vs_speed\n"
        "from rotbeam.plots.frequency import plot_frequency_vs_speed\n"
        "from rotbeam.io import save_figure\n"
        "import tempfile, os\n"
        "fig = plot_frequency_vs_speed(frequency_vs_speed(['PM'], 1, [0, 1]))\n"
        "save_figure(fig, os.path.join(tempfile.mkdtemp(), 'f'))\n"
        "print(matplotlib.get_backend(), 'matplotlib.pyplot' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["pdf", "False"]


def test_figures_7_to_12_use_the_style_table():
    from rotbeam.frequency.curves import backbone, frequency_vs_speed
    from rotbeam.plots.frequency import plot_backbones, plot_frequency_vs_speed

    curves = frequency_vs_speed(list(rotbeam.VARIANTS), 1, np.linspace(0, 1.5, 7))
    assert _check_model_lines(plot_frequency_vs_speed(curves), MODEL_STYLES) == 4
    amps = np.linspace(0, 0.3, 7)
    bbs = [backbone(n, 1, 1.0, amps, methods=("exact", "ttm1")) for n in ("PM", "KM", "KPM")]
    fig = plot_backbones(bbs)
    assert _check_model_lines(fig, MODEL_STYLES) == 6
    # KPM (1.667) sits far above PM and KM (1.18-1.23): its own panel, PM and KM below
    assert len(fig.axes) == 2
    top, bottom = ({ln.get_label().split()[0] for ln in ax.get_lines()} for ax in fig.axes)
    assert top == {"KPM"} and bottom == {"PM", "KM"}


def test_split_panels():
    from rotbeam.plots.frequency import split_panels

    assert split_panels({"PM": (1.18, 1.23), "KM": (1.18, 1.19), "KPM": (1.6671, 1.6672)}) == [
        ["KPM"],
        ["PM", "KM"],
    ]
    # modes 2-3: the curves overlap in range, one panel
    assert len(split_panels({"PM": (2.7, 3.3), "KM": (2.0, 2.75), "KPM": (2.8, 3.9)})) == 1


def test_response_and_adjudication_figures_use_the_style_table():
    from rotbeam.plots.adjudicate import error_figure_from_rows
    from rotbeam.studies.paper.forced_figures import paper_figure
    from rotbeam.studies.paper.plots import plot_paper_figure
    from rotbeam.studies.paper.stages_sim import adjudication_rows

    data = paper_figure(1, harmonics=1, backbone_points=5, max_amplitude=0.2)
    assert _check_model_lines(plot_paper_figure(data), MODEL_STYLES) >= 3
    rows = [{**r, **{f"{m}_N": r[f"{m}_6"] for m in MODEL_STYLES}} for r in adjudication_rows()]
    fig = error_figure_from_rows(
        rows, modes=[1, 2], speed_ratios=[0.0, 1.0], n_modes=6, models=tuple(MODEL_STYLES)
    )
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels[:2] == ["CM, 1 mode", "CM, 6 modes"] and len(labels) == 8
    handles = legend.legend_handles
    one, six = handles[2], handles[3]  # PM: one colour and dash, told apart by width + fill
    assert one.get_color() == six.get_color() and one.get_linestyle() == six.get_linestyle()
    assert six.get_linewidth() > 1.5 * one.get_linewidth()
    assert one.get_markerfacecolor() != six.get_markerfacecolor()
    # KPM's largest error (40-85 %) stays inside the frame
    lo, hi = fig.axes[0].get_ylim()
    kpm = max(100 * abs(r["KPM_1_error"]) for r in rows if r["speed_ratio"] <= 1.0)
    assert hi > 2 * kpm
    assert [ax.get_xlabel() for ax in fig.axes[::2]] == [
        "mode-1 tip amplitude / l",
        "mode-2 tip amplitude / l",
    ]


def test_line_key_names_the_drawn_styles():
    assert line_key(["PM", "KM"]) == "dashed blue: PM; dotted green: KM"


def test_simulation_figure_shows_the_motion_after_the_pulse_and_the_hub_speed():
    from rotbeam.plots.simulation import plot_run
    from rotbeam.simulation import spin_up

    r = spin_up(rotbeam.hub_beam_model("PM", 1), 0.5, duration=0.6)
    fig = plot_run(r, periods=5)
    q_all, q_after, hub, spec = fig.axes
    t0, t1 = q_after.get_xlim()
    period = 2 * np.pi / (r.spectrum().peak_frequency_ratio * r.omega_n)
    assert t0 == pytest.approx(r.pulse_end, abs=2 * r.sample_interval)
    assert t1 - t0 == pytest.approx(5 * period, abs=2 * r.sample_interval)
    (line,) = [ln for ln in hub.get_lines() if len(ln.get_xdata()) == r.time.size]
    np.testing.assert_allclose(line.get_ydata(), r.theta_dot / r.omega_n)
    assert line.get_ydata()[-1] == pytest.approx(0.5, rel=1e-2)
