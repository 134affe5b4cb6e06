"""File formats other tools read: the Nastran bulk-data deck of the bearing-load lines
(:mod:`pipeline.exchange.nastran`), written by the ``export`` stage for a housing FE model."""
