# Configuration of the kernels that the book build starts (tools/build_book.py points IPYTHONDIR
# here). The kernels run on this machine over loopback TCP, which ipykernel reports with a
# warning at every start; the build shows the chapters' own outputs and errors, not the
# kernels' start-up log. No history database is written.
c = get_config()  # noqa: F821
c.IPKernelApp.log_level = "ERROR"
c.HistoryManager.enabled = False
