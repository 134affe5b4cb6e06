"""Signal processing: Fourier lines of angle-periodic signals (:mod:`.fourier`), the line
library of the response spectra (:mod:`.lines`) and the spectra of a response file
(:mod:`.line_spectra`)."""
