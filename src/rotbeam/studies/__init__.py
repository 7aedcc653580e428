"""Studies: whole computations behind a report.

:mod:`.paper` reproduces the paper (``rotbeam paper``); :mod:`.blade` studies one real
blade (``rotbeam blade``). Both feed the one report engine, :mod:`.report`: one HTML
writer and style sheet, one trend classifier, the numbers of a sentence.
"""
