#include "pbvr_error.h"

const char* pbvr_strerror(int code)
{
  switch (code)
  {
    case PBVR_OK:
      return "no error";
    case PBVR_ERR_ARGUMENT:
      return "a parameter is out of its range";
    case PBVR_ERR_MEMORY:
      return "out of memory";
    case PBVR_ERR_TOO_MANY:
      return "the particle count exceeds the maximum";
    case PBVR_ERR_ABORTED:
      return "aborted";
    case PBVR_ERR_MESH:
      return "a cell refers to a point that does not exist";
    case PBVR_ERR_NO_PREGEN:
      return "layered sampling needs pre-generated particles";
    default:
      return "unknown error";
  }
}
