"""mvr_datasets: converters, preparation, embeddings and scene writing for mvr (see README.md)."""
__version__ = "0.1.0"
