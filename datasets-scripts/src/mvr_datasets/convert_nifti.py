"""NIfTI-1/2 volumes: 3-D (D = 1), 4-D X,Y,Z,D, or 5-D with dim4 = 1 and D in dim5."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .errors import DatasetError
from .volume import Volume, channel_names_from_nifti, to_float32, write_nifti


def read_nifti(path: str | os.PathLike) -> Volume:
    import nibabel as nib
    from nibabel.filebasedimages import ImageFileError

    path = Path(path)
    if not path.exists():
        raise DatasetError(path, "file", "an existing NIfTI file", "no such file")
    try:
        img = nib.load(path)
    except ImageFileError as e:
        raise DatasetError(path, "header", "a NIfTI-1/2 header (.nii/.nii.gz)", str(e)) from None
    except (OSError, EOFError, ValueError) as e:  # truncated .gz, unreadable
        raise DatasetError(path, "header", "a readable NIfTI-1/2 header", f"{type(e).__name__}: {e}") from None
    if not isinstance(img, (nib.Nifti1Image, nib.Nifti2Image)):
        raise DatasetError(path, "format", "a NIfTI-1/2 image", type(img).__name__)
    shape = tuple(int(s) for s in img.shape)
    if len(shape) == 3:
        size, d = shape, 1
    elif len(shape) == 4:
        size, d = shape[:3], shape[3]
    elif len(shape) == 5 and shape[3] == 1:
        size, d = shape[:3], shape[4]
    else:
        raise DatasetError(path, "dim", "3-D X,Y,Z, 4-D X,Y,Z,D or 5-D X,Y,Z,1,D", f"shape {shape}")
    if min(size) < 1 or d < 1:
        raise DatasetError(path, "dim", "every dimension >= 1", f"shape {shape}")
    dt = img.get_data_dtype()
    if dt.kind not in "biuf" or dt.names is not None:
        raise DatasetError(path, "datatype", "real scalar voxels (integer or float)", str(dt))
    try:
        raw = np.asanyarray(img.dataobj)  # applies scl_slope / scl_inter
    except (OSError, EOFError, ValueError) as e:
        n_bytes = int(np.prod(shape)) * dt.itemsize
        raise DatasetError(path, "data", f"{n_bytes} bytes of voxel data ({shape} x {dt})",
                           f"{type(e).__name__}: {e}") from None
    from .prepare import check_input_dtype

    notes = check_input_dtype(raw, path)
    data = to_float32(raw, path, "data").reshape(size + (d,), order="F")
    zooms = [float(z) for z in img.header.get_zooms()[:3]]
    spacing = tuple(z if np.isfinite(z) and z > 0 else 1.0 for z in zooms)
    names = channel_names_from_nifti(img)
    if names is not None and len(names) != d:
        names = None
    return Volume(np.asfortranarray(data), spacing=spacing, channel_names=names, source=str(path),  # type: ignore[arg-type]
                  meta={"input_dtype": dt.str, "notes": notes})


def convert_nifti(src: str | os.PathLike, out: str | os.PathLike, channels=None) -> Volume:
    from .volume import select_channels

    vol = read_nifti(src)
    idx = select_channels(vol.names(), channels, src)
    if idx != list(range(vol.dims)):
        vol = Volume(np.asfortranarray(vol.data[..., idx]), vol.spacing, [vol.names()[i] for i in idx], vol.source)
    write_nifti(vol, out)
    return vol
