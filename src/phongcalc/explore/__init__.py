"""``phongcalc explore``: a terminal app to turn a problem's knobs and watch the derivation follow.

:mod:`.model` is the one adapter between the app and the library (loading, the derivation and its
printer, pictures, checking, saving); :mod:`.app` and :mod:`.widgets` are the Textual layer and
import textual, so only ``phongcalc explore`` loads it.
"""
