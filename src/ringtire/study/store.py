"""Finished batches on disk: one ``.npz`` per batch in a folder beside the results, and its manifest.

A study that writes ``results.nc`` keeps its batches in ``results.nc.parts/`` as they finish
(``batch_000012.npz``: the design numbers, every output, the status texts) with ``manifest.json`` naming
the study (its fingerprint, the number of designs, the batch size). ``--resume`` reads the batches there and
recomputes only the missing ones, after checking that the manifest is this study's; the folder is removed
once the results are written.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import numpy as np

from ..exceptions import ParameterError
from .evaluate import Batch
from .spec import Study

__all__ = ["PartStore", "manifest_for"]


def manifest_for(study: Study, batch_size: int) -> dict[str, object]:
    """What a store records of the study that made it."""
    return {
        "fingerprint": study.fingerprint(),
        "method": study.method,
        "designs": study.size,
        "batch_size": batch_size,
        "outputs": list(study.outputs),
        "study": study.text,
        "base_case": study.base_text,
    }


class PartStore:
    """The batch files of one study in ``folder`` (see the module docstring)."""

    def __init__(self, folder: str | Path, study: Study, batch_size: int, *, resume: bool, force: bool) -> None:
        self.folder = Path(folder)
        wanted = manifest_for(study, batch_size)
        manifest = self.folder / "manifest.json"
        if self.folder.exists() and not resume:
            if not force:
                raise ParameterError(
                    f"{self.folder}: the batches of an unfinished study are there: --resume to finish it, "
                    "--force to start over"
                )
            shutil.rmtree(self.folder)
        if self.folder.exists():
            try:
                found = json.loads(manifest.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                raise ParameterError(f"--resume {self.folder}: no readable manifest.json: not a study store") from None
            difference = _difference(found, wanted)
            if difference:
                raise ParameterError(f"--resume {self.folder}: made by a different study: {difference}")
        else:
            self.folder.mkdir(parents=True)
            manifest.write_text(json.dumps(wanted, indent=1), encoding="utf-8")

    def path(self, k: int) -> Path:
        return self.folder / f"batch_{k:06d}.npz"

    def done(self) -> set[int]:
        """The numbers of the batches on disk."""
        return {int(p.stem.split("_")[1]) for p in self.folder.glob("batch_*.npz")}

    def write(self, k: int, batch: Batch) -> None:
        """Write batch ``k`` (to a temporary name first, so that a killed run leaves no half-written batch)."""
        tmp = self.folder / f"tmp_{k:06d}.npz"
        arrays = {f"value_{name}": v for name, v in batch.values.items()}
        np.savez(tmp, index=batch.index, status=np.array(batch.status, dtype=str), **arrays)
        os.replace(tmp, self.path(k))

    def read(self, k: int) -> Batch:
        with np.load(self.path(k)) as data:
            values = {name[6:]: data[name] for name in data.files if name.startswith("value_")}
            return Batch(index=data["index"], values=values, status=tuple(str(s) for s in data["status"]))

    def remove(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)


def _difference(found: dict[str, object], wanted: dict[str, object]) -> str:
    """How a store's manifest differs from this study's, in words ("" if it does not)."""
    names = {
        "study": "the study file differs",
        "base_case": "the base case differs",
        "method": f"designs by {found.get('method')} vs {wanted['method']}",
        "outputs": f"outputs {found.get('outputs')} vs {wanted['outputs']}",
        "designs": f"{found.get('designs')} designs vs {wanted['designs']}",
        "batch_size": f"batch size {found.get('batch_size')} vs {wanted['batch_size']}",
        "fingerprint": "fingerprint differs",
    }
    return next((text for key, text in names.items() if found.get(key) != wanted[key]), "")
