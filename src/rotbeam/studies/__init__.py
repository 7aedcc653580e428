"""Studies: whole computations behind a report.

:mod:`.paper` reproduces the paper (``rotbeam paper``); :mod:`.blade` studies one real
blade (``rotbeam blade``).
"""
