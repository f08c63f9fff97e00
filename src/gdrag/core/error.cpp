#include "gdrag/core/error.hpp"
