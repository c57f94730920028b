import numpy as np
import pytest

from conftest import no_temp_files
from mvr_datasets.errors import DatasetError
from mvr_datasets.plot import pareto_front, plot_pareto


def test_pareto_front():
    x = np.array([10, 5, 20, 5, 1, 30.0])
    y = np.array([0.5, 0.8, 0.1, 0.9, 2.0, 0.1])
    assert pareto_front(x, y).tolist() == [4, 1, 0, 2]


def test_plot_png(tmp_path):
    csv = tmp_path / "bench.csv"
    csv.write_text("config,mode,ms_per_frame,error,extra\n"
                   "hnsw-k8,full,120,0.02,a\nhnsw-k4,full,80,0.05,b\nivf-1,full,60,0.30,c\n"
                   "nn,nn,5,0.6,d\nembedded,embedded,9,0.4,e\nslow,full,300,0.05,f\n")
    out = tmp_path / "pareto.png"
    info = plot_pareto(csv, out)
    assert info["points"] == 6 and info["front"] == ["nn", "embedded", "ivf-1", "hnsw-k4", "hnsw-k8"]
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    assert no_temp_files(tmp_path) == []


def test_custom_columns(tmp_path):
    csv = tmp_path / "b.csv"
    csv.write_text("name,t,rmse\na,1,3\nb,2,1\n")
    out = tmp_path / "p.png"
    info = plot_pareto(csv, out, x="t", y="rmse", label="name", group=None, log_x=True, log_y=True)
    assert info["front"] == ["a", "b"] and out.exists()


def _assert_malformed(plot, tmp_path, csv_name, text, field):
    """A bad CSV: the error names the file and the field, and no PNG (nor a temp file) is left."""
    csv = tmp_path / csv_name
    csv.write_text(text)
    out = tmp_path / "p.png"
    with pytest.raises(DatasetError) as e:
        plot(csv, out)
    assert e.value.field == field and str(csv) in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []


@pytest.mark.parametrize("text,field", [
    ("", "header"),
    ("config,mode,ms_per_frame\na,b,1\n", "column 'error'"),
    ("config,mode,ms_per_frame,error\n", "rows"),
    ("config,mode,ms_per_frame,error\na,b,fast,1\n", "line 2, column 'ms_per_frame'"),
    ("config,mode,ms_per_frame,error\na,b,1,nan\n", "line 2, column 'error'"),
    ("config,mode,ms_per_frame,error\na,b,1\n", "line 2"),
])
def test_malformed(tmp_path, text, field):
    _assert_malformed(plot_pareto, tmp_path, "b.csv", text, field)


def test_output_must_be_png(tmp_path):
    (tmp_path / "b.csv").write_text("config,mode,ms_per_frame,error\na,b,1,1\n")
    with pytest.raises(DatasetError, match="png"):
        plot_pareto(tmp_path / "b.csv", tmp_path / "p.svg")


# ------------------------------------------------------------------ mvr bench / mvr bench-full figures

from itertools import combinations  # noqa: E402

from mvr_datasets.cli import plot_main  # noqa: E402
from mvr_datasets.plot import (LABEL_GID, full_figure, label_boxes, plot_bench,  # noqa: E402
                               plot_full)

PNG = b"\x89PNG\r\n\x1a\n"
# The headers `mvr bench` and `mvr bench-full` wrote before their RSS / GL renderer / index columns
# (src/bench/ModeBench.cpp, FullDataBenchCsv.cpp write more columns; the plots read them by name).
BENCH_HEADER = "size,mode,ess,median_ms,min_ms,max_ms,ratio_to_baseline,runs,backend,renderer_string\n"
FULL_HEADER = ("config,group,backend,M,efC,ef,nlist,nprobe,k,mst,mst_slack,aggregation,skip_masked,wave_ert,"
               "retire_factor,refine_spread,refine_ef,tight_cells,corner_seed,field,exact_max_points,mixture_search,"
               "library_search,rays_measured,rays_frame,samples_measured,samples_frame,searched,searched_by_cell,"
               "tight,corner,air,air_searched,retired_rays,seconds_measured,seconds_per_frame,us_per_sample,"
               "speedup_vs_reference,field_build_s,region_error,region_error_common,image_mean_abs,"
               "image_over_2_255,relevant_samples,relevant_tight,region_error_in_tight,exact_queries,exact_seconds\n")


def _bench_csv(d, rows, *, ess=None):
    lines = [BENCH_HEADER]
    for size, mode, e, med, ratio in rows:
        lines.append(f'{size},{mode},{e},{med},{med},{med},{ratio},3,egl,"llvmpipe (LLVM 15.0.6, 256 bits)"\n')
    p = d / "bench.csv"
    p.write_text("".join(lines))
    if ess is not None:
        (d / "ess_speedup.csv").write_text("size,mode,speedup\n" + "".join(f"{s},{m},{v}\n" for s, m, v in ess))
    return p


def _full_row(name, group, seconds, error):
    fields = FULL_HEADER.strip().split(",")
    vals = {f: "0" for f in fields}
    vals.update(config=f'"{name}"', group=group, backend="hnsw", aggregation="mean", seconds_per_frame=str(seconds),
                region_error=str(error), relevant_tight="", region_error_in_tight="")
    return ",".join(vals[f] for f in fields) + "\n"


def _full_csv(d, points, name="bench_full.csv"):
    p = d / name
    p.write_text(FULL_HEADER + "".join(_full_row(*pt) for pt in points))
    return p


def _disjoint(boxes):
    return [(a, b) for (ta, a), (tb, b) in combinations(boxes, 2)
            if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]]


def test_bench_figure(tmp_path):
    rows = [("64x64", "baseline", "-", 0.5, 1.0), ("128x128", "baseline", "-", 1.4, 1.0)]
    for size in ("64x64", "128x128"):
        for mode, r in (("nn", 1.3), ("preclass", 2.1), ("embedded", 3.5)):
            rows += [(size, mode, "on", 1, r), (size, mode, "off", 2, r * 1.6)]
        rows.append((size, "mip", "n/a", 0.4, 0.7))
    ess = [(s, m, 1.6) for s in ("64x64", "128x128") for m in ("nn", "preclass", "embedded")]
    ess += [("64x64", "mip", "n/a"), ("128x128", "mip", "n/a")]
    csv = _bench_csv(tmp_path, rows, ess=ess)
    out = tmp_path / "bench.png"
    info = plot_bench(csv, out)
    assert info["modes"] == ["nn", "preclass", "embedded", "mip"] and info["sizes"] == ["64x64", "128x128"]
    assert info["ess_panel"] and not info["log"] and not info["ess_log"]
    # one value label per dot (12 + 2 ratios, 6 speed-ups), none overlapping another; mip has no
    # ESS (speed-up n/a): it is drawn once, in the ratio panel, and the ESS legend names it
    assert len(info["value_boxes"]) == 20
    assert info["ess_modes"] == ["nn", "preclass", "embedded"] and info["no_ess"] == ["mip"]
    assert info["ytick_labels"].count("mip") == 1
    assert "no ESS (not drawn): mip" in info["texts"]
    assert _disjoint([("", b) for b in info["value_boxes"]]) == []
    data = out.read_bytes()
    assert data[:8] == PNG and len(data) > 20000
    assert no_temp_files(tmp_path) == []


def test_bench_names_the_gl_renderer_that_timed_it(tmp_path):
    # bench.csv as mvr bench writes it now: gl_renderer is what did the timing; on a software
    # rasteriser the figure says so and never calls it GPU time.
    header = BENCH_HEADER.strip() + ",peak_rss_bytes,volume_bytes,rss_to_volume,gl_renderer\n"
    ctx = '"llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6 (EGL 1.5, surfaceless)"'
    body = "".join(f'32x32,{m},{e},{t},{t},{t},{r},3,egl,{ctx},120000000,65536,1831.055,"llvmpipe (LLVM 15.0.6, 256 bits)"\n'
                   for m, e, t, r in (("baseline", "-", 1.0, 1.0), ("nn", "on", 2.0, 2.0)))
    (tmp_path / "bench.csv").write_text(header + body)
    info = plot_bench(tmp_path / "bench.csv", tmp_path / "b.png")
    assert info["timer"] == "llvmpipe (LLVM 15.0.6, 256 bits) — software rasteriser, CPU time"
    assert any(info["timer"] in t for t in info["texts"])
    assert not any("GPU" in t for t in info["texts"])
    # an older bench.csv without gl_renderer: the first part of renderer_string
    csv = _bench_csv(tmp_path, [("32x32", "baseline", "-", 1.0, 1.0), ("32x32", "nn", "on", 2.0, 2.0)])
    assert plot_bench(csv, tmp_path / "c.png")["timer"].startswith("llvmpipe (LLVM 15.0.6, 256 bits) — software")
    # a hardware renderer is named as it is
    (tmp_path / "bench.csv").write_text(header + body.replace('"llvmpipe (LLVM 15.0.6, 256 bits)"\n',
                                                              '"NVIDIA H100 PCIe/PCIe/SSE2"\n'))
    assert plot_bench(tmp_path / "bench.csv", tmp_path / "d.png")["timer"] == "NVIDIA H100 PCIe/PCIe/SSE2"


def test_bench_log_axis_and_no_ess_panel(tmp_path):
    csv = _bench_csv(tmp_path, [("32x32", "baseline", "-", 0.1, 1), ("32x32", "nn", "on", 0.2, 2.0),
                                ("32x32", "full", "n/a", 50, 500.0), ("32x32", "mip", "n/a", 0.1, "nan")])
    info = plot_bench(csv, tmp_path / "b.png")
    assert info["log"] and not info["ess_panel"]
    # the ess_speedup.csv beside it is picked up unless told otherwise
    (tmp_path / "ess_speedup.csv").write_text("size,mode,speedup\n32x32,nn,2.5\n32x32,full,n/a\n32x32,mip,n/a\n")
    assert plot_bench(csv, tmp_path / "b.png")["ess_panel"]
    assert not plot_bench(csv, tmp_path / "b.png", ess_csv=False)["ess_panel"]


@pytest.mark.parametrize("text,field", [
    ("size,mode,ess,median_ms\n32x32,nn,on,1\n", "column 'ratio_to_baseline'"),
    (BENCH_HEADER + "32x32,nn,maybe,1,1,1,1.2,3,egl,x\n", "line 2, column 'ess'"),
    (BENCH_HEADER + "32x32,nn,on,1,1,1,fast,3,egl,x\n", "line 2, column 'ratio_to_baseline'"),
    (BENCH_HEADER + "32x32,nn,on,1,1,1,-2,3,egl,x\n", "line 2, column 'ratio_to_baseline'"),
    (BENCH_HEADER + "32x32,baseline,-,1,1,1,1,3,egl,x\n", "rows"),
    (BENCH_HEADER + "32x32,nn,on,1,1,1,1.2,3,egl,x\n32x32,nn,on,1,1,1,1.3,3,egl,x\n", "line 3"),
    (BENCH_HEADER + "32x32,nn,on,1,1,1,1.2,3\n", "line 2"),
    (BENCH_HEADER, "rows"),
])
def test_bench_malformed(tmp_path, text, field):
    _assert_malformed(plot_bench, tmp_path, "bench.csv", text, field)


def test_bench_bad_ess_csv(tmp_path):
    csv = _bench_csv(tmp_path, [("32x32", "baseline", "-", 0.1, 1), ("32x32", "nn", "on", 0.2, 2.0)],
                     ess=[("32x32", "nn", "quick")])
    with pytest.raises(DatasetError) as e:
        plot_bench(csv, tmp_path / "b.png")
    assert e.value.file == str(tmp_path / "ess_speedup.csv") and e.value.field == "line 2, column 'speedup'"
    with pytest.raises(DatasetError, match="no such file"):
        plot_bench(csv, tmp_path / "b.png", ess_csv=tmp_path / "none.csv")


def _crowded_points(rng, n=70):
    """A crowded grid run: many points in a small region, a clear front, default and reference off it."""
    pts = [("reference", "preset", 9.0, 0.004), ("default", "preset", 2.0, 0.02),  # neither on the front
           ("exact-ish", "hnsw", 20.0, 0.0005), ("fast", "skip", 0.3, 0.2), ("middle", "skip", 1.5, 0.01),
           ("better", "hnsw", 8.0, 0.003)]
    for k in range(n):
        t = 10 ** rng.uniform(0.0, 0.8)
        pts.append((f"C k{k % 4} ef{8 * (k % 5 + 1)} d0.{k}", ["corner+", "skip", "hnsw", "k"][k % 4], round(t, 4),
                    round(0.03 * 10 ** rng.uniform(0, 0.5), 6)))
    return pts


def test_full_figure_front_named_and_labels_disjoint(tmp_path, rng):
    pts = _crowded_points(rng)
    csv = _full_csv(tmp_path, pts)
    fig, info = full_figure(csv)
    try:
        x = np.array([p[2] for p in pts])
        y = np.array([p[3] for p in pts])
        expect = [pts[i][0] for i in pareto_front(x, y)]
        assert info["front"] == expect and info["front"][:1] == ["fast"] and info["front"][-1] == "exact-ish"
        assert info["front_points"] == [(pts[i][2], pts[i][3]) for i in pareto_front(x, y)]
        assert "default" not in info["front"] and "reference" not in info["front"]
        assert info["named"] == ["default", "reference"]
        assert {"default", "reference"} <= set(info["labelled"])
        assert set(info["front"]) <= set(info["labelled"])  # this front has room for all its labels
        assert info["unlabelled"], "the crowded cluster should leave some points unlabelled"
        assert len(info["labelled"]) + len(info["unlabelled"]) == len(pts)
        boxes = label_boxes(fig)
        assert sorted(t for t, _ in boxes) == sorted(info["labelled"])
        assert _disjoint(boxes) == []
        ax = fig.axes[0]
        a = ax.get_window_extent()
        assert all(a.x0 <= b[0] and b[2] <= a.x1 and a.y0 <= b[1] and b[3] <= a.y1 for _, b in boxes)
        # the front is drawn as a step line through its points, fastest first
        steps = [ln for ln in ax.get_lines() if ln.get_label() == "Pareto front"]
        assert len(steps) == 1 and list(steps[0].get_xdata()) == [p[0] for p in info["front_points"]]
        assert ax.get_xscale() == "log" and info["y_scale"] == "log"
        # default and reference are labelled in bold
        bold = {t.get_text() for t in ax.texts if t.get_gid() == LABEL_GID and t.get_fontweight() == "bold"}
        assert bold == {"default", "reference"}
    finally:
        import matplotlib.pyplot as plt

        plt.close(fig)


def test_full_png_and_determinism(tmp_path, rng):
    csv = _full_csv(tmp_path, _crowded_points(rng, 40))
    a = plot_full(csv, tmp_path / "a.png")
    b = plot_full(csv, tmp_path / "b.png")
    assert a["label_boxes"] == b["label_boxes"] and a["labelled"] == b["labelled"]
    assert _disjoint(a["label_boxes"]) == []
    data = (tmp_path / "a.png").read_bytes()
    assert data[:8] == PNG and len(data) > 20000
    assert no_temp_files(tmp_path) == []


def test_full_zero_error_and_few_points(tmp_path):
    # The reference itself can have error 0 (symlog axis), and a two-point run still plots.
    csv = _full_csv(tmp_path, [("reference", "preset", 5.0, 0.0), ("default", "preset", 0.5, 0.02),
                               ("S ef8", "hnsw", 0.2, 0.3)])
    info = plot_full(csv, tmp_path / "f.png")
    assert info["y_scale"] == "symlog" and info["front"] == ["S ef8", "default", "reference"]
    assert set(info["labelled"]) == {"reference", "default", "S ef8"} and info["unlabelled"] == []
    csv2 = _full_csv(tmp_path, [("default", "preset", 0.5, 0.02), ("reference", "preset", 0.6, 0.03)], "two.csv")
    info = plot_full(csv2, tmp_path / "two.png")
    assert info["front"] == ["default"] and info["y_scale"] == "linear" and info["unlabelled"] == []


@pytest.mark.parametrize("text,field", [
    ("config,group,seconds_per_frame\na,b,1\n", "column 'region_error'"),
    ("config,seconds_per_frame,region_error\na,1,0.1\n", "column 'group'"),
    ("config,group,seconds_per_frame,region_error\na,b,0,0.1\n", "line 2, column 'seconds_per_frame'"),
    ("config,group,seconds_per_frame,region_error\na,b,1,0.1\nc,d,1,lots\n", "line 3, column 'region_error'"),
    ("config,group,seconds_per_frame,region_error\n", "rows"),
    ("", "header"),
])
def test_full_malformed(tmp_path, text, field):
    _assert_malformed(plot_full, tmp_path, "bench_full.csv", text, field)


def test_full_zero_time_message(tmp_path):
    csv = tmp_path / "bench_full.csv"
    csv.write_text("config,group,seconds_per_frame,region_error\na,b,0,0.1\n")
    with pytest.raises(DatasetError, match=r"expected a finite number > 0, found '0'"):
        plot_full(csv, tmp_path / "f.png")


def test_cli_bench_full_pareto(tmp_path, rng, capsys):
    bench = _bench_csv(tmp_path, [("32x32", "baseline", "-", 0.1, 1), ("32x32", "nn", "on", 0.2, 2.0)])
    assert plot_main(["bench", str(bench), "-o", str(tmp_path / "bench.png")]) == 0
    assert (tmp_path / "bench.png").read_bytes()[:8] == PNG
    assert plot_main(["bench", str(bench), "-q"]) == 0 and (tmp_path / "bench.png").exists()  # default -o
    full = _full_csv(tmp_path, _crowded_points(rng, 10))
    assert plot_main(["full", str(full), "-o", str(tmp_path / "full.png")]) == 0
    assert "full.png" in capsys.readouterr().err and (tmp_path / "full.png").read_bytes()[:8] == PNG
    generic = tmp_path / "g.csv"
    generic.write_text("config,mode,ms_per_frame,error\na,m,1,0.5\nb,m,2,0.1\n")
    assert plot_main(["pareto", str(generic), str(tmp_path / "g1.png")]) == 0
    assert plot_main([str(generic), str(tmp_path / "g2.png")]) == 0  # the default mode is pareto
    capsys.readouterr()
    bad = tmp_path / "bad.csv"
    bad.write_text("config,group,seconds_per_frame\na,b,1\n")
    assert plot_main(["full", str(bad), "-o", str(tmp_path / "bad.png")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mvr-plot: error: ") and "bad.csv: column 'region_error': expected a column" in err
    assert plot_main(["bench", str(bad), "-o", str(tmp_path / "bad.png")]) == 2
    assert "bad.csv: column 'size'" in capsys.readouterr().err
    assert plot_main(["full", str(full), "-o", str(tmp_path / "full.svg")]) == 2
    assert not (tmp_path / "bad.png").exists() and no_temp_files(tmp_path) == []


def test_the_overlap_checker_itself():
    # The tests' own overlap rule (independent of plot._overlap): overlapping boxes are reported,
    # boxes that only touch or lie apart are not.
    a, b, c, d = (0, 0, 10, 10), (5, 5, 15, 15), (10, 0, 20, 10), (30, 30, 40, 40)
    assert len(_disjoint([("a", a), ("b", b)])) == 1
    assert _disjoint([("a", a), ("c", c), ("d", d)]) == []
