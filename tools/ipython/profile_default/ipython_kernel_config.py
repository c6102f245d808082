# Configuration of the kernels that the book build starts (tools/build_book.py points IPYTHONDIR
# here). The kernels run on this machine over loopback TCP, which ipykernel reports with a
# warning at every start; the build shows the chapters' own outputs and errors, not the
# kernels' start-up log. No history database is written.
c = get_config()  # noqa: F821
c.IPKernelApp.log_level = "ERROR"
c.HistoryManager.enabled = False
# A dask cluster started with dashboard_address=None still binds its scheduler's HTTP server to
# port 8787; when another cluster holds that port (another chapter's, in the parallel build or in
# the test suite's nbval run beside it, or any other on the machine), distributed takes a free
# port and warns about it into the chapter's stderr output. The warning is about what else runs
# on the machine, not about the chapter: the build's kernels ignore that one warning.
c.IPKernelApp.exec_lines = [
    "import warnings as _w; _w.filterwarnings('ignore', message='Port 8787 is already in use',"
    " category=UserWarning, module='distributed.node'); del _w"
]
