// .csv embeddings (fuzz_embedding.inc).
#define MVR_FUZZ_EXT ".csv"
#include "fuzz_embedding.inc"
