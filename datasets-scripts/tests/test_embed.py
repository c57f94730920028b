import numpy as np
import pytest

from conftest import blob_features
from mvr_datasets.embed import EmbedOptions, embed_features, normalized
from mvr_datasets.errors import DatasetError

FAST = dict(n_iter=250, early_exaggeration_iter=125, quiet=True)


def _cluster_purity(emb: np.ndarray, labels: np.ndarray) -> float:
    """Fraction of points whose nearest other point in the embedding has the same label."""
    from sklearn.neighbors import NearestNeighbors

    _, idx = NearestNeighbors(n_neighbors=2).fit(emb).kneighbors(emb)
    return float(np.mean(labels[idx[:, 1]] == labels))


@pytest.fixture
def blobs(rng):
    centres = np.array([[0] * 8, [5] * 8, [0, 5] * 4], dtype=float)
    return blob_features(200, centres, rng)


def test_tsne_seeded_reproducible_and_separates(blobs):
    x, lab = blobs
    a = embed_features(x, None, EmbedOptions(seed=3, **FAST))
    b = embed_features(x, None, EmbedOptions(seed=3, **FAST))
    assert a.embedding.dtype == np.float32 and a.embedding.shape == (600, 2)
    assert np.array_equal(a.embedding, b.embedding)  # bitwise
    assert a.method == "t-SNE (bh)" and a.n_fitted == 600 and a.n_placed == 0
    assert _cluster_purity(a.embedding, lab) > 0.97
    c = embed_features(x, None, EmbedOptions(seed=4, **FAST))
    assert not np.array_equal(a.embedding, c.embedding)


def test_tsne_force_fft(blobs):
    x, _ = blobs
    r = embed_features(x[::3], None, EmbedOptions(tsne_gradient="fft", n_iter=15, early_exaggeration_iter=15,
                                                  quiet=True))
    assert r.method == "t-SNE (fft)" and np.isfinite(r.embedding).all()


@pytest.mark.parametrize("placement", ["transform", "knn"])
def test_subsample_and_place(blobs, placement):
    x, lab = blobs
    r = embed_features(x, None, EmbedOptions(max_points=240, placement=placement, seed=0, **FAST))
    assert r.n_fitted == 240 and r.n_placed == 360 and placement in r.method
    assert _cluster_purity(r.embedding, lab) > 0.95
    r2 = embed_features(x, None, EmbedOptions(max_points=240, placement=placement, seed=0, **FAST))
    assert np.array_equal(r.embedding, r2.embedding)


def test_duplicates_share_positions_background_in_corner(blobs):
    x, lab = blobs
    x = np.concatenate([x, x[:50], np.zeros((30, x.shape[1]), np.float32)])
    mask = np.zeros(len(x), bool)
    mask[-30:] = True
    r = embed_features(x, mask, EmbedOptions(seed=0, **FAST))
    assert r.n_unique == 600 and r.n_background == 30 and r.n_voxels == 680
    np.testing.assert_array_equal(r.embedding[600:650], r.embedding[:50])
    fg = r.embedding[:650]
    corner = fg.min(axis=0)
    np.testing.assert_array_equal(r.embedding[-30:], np.broadcast_to(corner, (30, 2)))
    # the background does not change the bounds mvr normalises with
    np.testing.assert_array_equal(r.embedding.min(axis=0), corner)
    np.testing.assert_array_equal(r.embedding.max(axis=0), fg.max(axis=0))


def test_umap_seeded_reproducible(blobs):
    x, lab = blobs
    x, lab = x[::2], lab[::2]
    a = embed_features(x, None, EmbedOptions(method="umap", seed=1, umap_epochs=100, quiet=True))
    b = embed_features(x, None, EmbedOptions(method="umap", seed=1, umap_epochs=100, quiet=True))
    assert a.method == "UMAP" and np.array_equal(a.embedding, b.embedding)
    assert _cluster_purity(a.embedding, lab) > 0.95
    c = embed_features(x, None, EmbedOptions(method="umap", seed=1, umap_epochs=100, max_points=150,
                                             quiet=True))
    assert c.n_placed == 150 and "knn" in c.method


def test_errors(blobs):
    x, _ = blobs
    with pytest.raises(DatasetError, match="at least 5 distinct"):
        embed_features(np.ones((50, 3), np.float32), None, EmbedOptions(quiet=True))
    with pytest.raises(DatasetError, match="--method"):
        embed_features(x, None, EmbedOptions(method="pca", quiet=True))
    with pytest.raises(DatasetError, match="mask"):
        embed_features(x, np.zeros(3, bool), EmbedOptions(quiet=True))
    bad = x.copy()
    bad[3, 1] = np.nan
    with pytest.raises(DatasetError, match="finite"):
        embed_features(bad, None, EmbedOptions(quiet=True))


def test_normalized_matches_mvr_rule():
    e = np.array([[0, 5], [2, 5], [4, 5]], np.float32)
    np.testing.assert_allclose(normalized(e), [[0, 0.5], [0.5, 0.5], [1, 0.5]])


def test_progress_is_readable(blobs, capsys):
    """The log says how far the fit is in percent and in words, not raw iteration counters
    ("250/500") or bare KL values (the transform placement's KL of a partial map is meaningless)."""
    import re

    x, _ = blobs
    embed_features(x, None, EmbedOptions(seed=1, n_iter=100, early_exaggeration_iter=50, progress_every=25,
                                         max_points=300, placement="transform"))
    err = capsys.readouterr().err
    lines = [ln.strip() for ln in err.splitlines() if ln.strip()]
    fit = [ln for ln in lines if ln.startswith("t-SNE fit:")]
    pct = [int(m.group(1)) for ln in fit if (m := re.match(r"t-SNE fit: (\d+) %", ln))]
    assert pct == sorted(pct) and pct[-1] == 100 and len(pct) == 6, fit   # 150 iterations, every 25
    assert any("early exaggeration" in ln for ln in fit) and any("refinement" in ln for ln in fit)
    assert any(re.search(r"about \d+ s left", ln) for ln in fit)
    assert not re.search(r"\b\d+/\d+\b", err), err                         # no raw "250/500"
    kl = [ln for ln in lines if "KL" in ln]
    assert len(kl) == 1 and "lower is better" in kl[0], kl                # once, explained
    placed = [ln for ln in lines if ln.startswith("placing the points not fitted")]
    assert placed and placed[-1].startswith("placing the points not fitted (t-SNE transform): 100 % (300 of 300")
