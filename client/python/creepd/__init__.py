"""creepd: the Python client of the creepd daemon.

    import creepd
    c = creepd.Client("http://127.0.0.1:8080", token="creepd_...")
    job = c.submit({"kind": "landscape", "preset": "ocr-fig5"})  # waits
    ds = c.dataset(job["id"])          # xarray.Dataset, named dims and units
    creepd.plot_hillslope(ds)

Errors from the server raise creepd.ApiError with its code, message and
field (docs/daemon.md, "HTTP behaviour").
"""
from .client import Client
from .errors import ApiError, ChecksumError, CreepdError, IncompleteDownload, JobFailed
from .dataset import open_dataset
from .plots import plot_collapse, plot_hillslope, plot_profiles

__all__ = ["Client", "ApiError", "ChecksumError", "CreepdError", "IncompleteDownload", "JobFailed",
           "open_dataset", "plot_collapse", "plot_hillslope", "plot_profiles"]
__version__ = "0.1.0"
