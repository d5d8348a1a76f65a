// Carries the precompiled <torch/torch.h> shared by every torch component.
#include <torch/torch.h>
