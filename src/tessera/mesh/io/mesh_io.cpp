#include "tessera/mesh/io/mesh_io.h"
