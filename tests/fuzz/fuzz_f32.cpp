// .f32 embeddings (fuzz_embedding.inc).
#define MVR_FUZZ_EXT ".f32"
#include "fuzz_embedding.inc"
