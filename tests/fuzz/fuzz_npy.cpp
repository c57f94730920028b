// .npy embeddings (fuzz_embedding.inc).
#define MVR_FUZZ_EXT ".npy"
#include "fuzz_embedding.inc"
