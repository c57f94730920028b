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


@pytest.mark.parametrize("text,field", [
    ("", "header"),
    ("config,mode,ms_per_frame\na,b,1\n", "column 'error'"),
    ("config,mode,ms_per_frame,error\n", "rows"),
    ("config,mode,ms_per_frame,error\na,b,fast,1\n", "line 2, column 'ms_per_frame'"),
    ("config,mode,ms_per_frame,error\na,b,1,nan\n", "line 2, column 'error'"),
    ("config,mode,ms_per_frame,error\na,b,1\n", "line 2"),
])
def test_malformed(tmp_path, text, field):
    csv = tmp_path / "b.csv"
    csv.write_text(text)
    out = tmp_path / "p.png"
    with pytest.raises(DatasetError) as e:
        plot_pareto(csv, out)
    assert e.value.field == field and str(csv) in str(e.value)
    assert not out.exists() and no_temp_files(tmp_path) == []


def test_output_must_be_png(tmp_path):
    (tmp_path / "b.csv").write_text("config,mode,ms_per_frame,error\na,b,1,1\n")
    with pytest.raises(DatasetError, match="png"):
        plot_pareto(tmp_path / "b.csv", tmp_path / "p.svg")
