"""Signal processing: the line library of the response spectra (:mod:`.lines`) and the
spectra of a response file (:mod:`.line_spectra`)."""
