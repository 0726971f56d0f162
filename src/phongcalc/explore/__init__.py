"""``phongcalc explore``: a terminal app to turn a problem's knobs and watch the derivation follow.

:mod:`.model` (the scene: loading, fields, nudges, saving) and :mod:`.views` (the derivation and
its printer, pictures, checking) are the adapters between the app and the library; :mod:`.app`
and :mod:`.widgets` are the Textual layer and import textual, so only ``phongcalc explore``
loads it.
"""
