"""Unit tests draw off-screen: the Agg backend, set in this process only (the notebooks'
kernels under nbval and the browser tests' servers keep their own backend)."""
import matplotlib

matplotlib.use("Agg")
