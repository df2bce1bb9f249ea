/* Error codes of the core; every public function that can fail returns one. */
#ifndef PBVR_ERROR_H
#define PBVR_ERROR_H

enum
{
  PBVR_OK = 0,
  PBVR_ERR_ARGUMENT = -1,     /* a parameter out of its documented range */
  PBVR_ERR_MEMORY = -2,       /* an allocation failed */
  PBVR_ERR_TOO_MANY = -3,     /* the particle count exceeds the caller's maximum */
  PBVR_ERR_ABORTED = -4,      /* the progress callback asked to stop */
  PBVR_ERR_MESH = -5,         /* a cell refers to a point that does not exist */
  PBVR_ERR_NO_PREGEN = -6     /* LAYERED without pre-generated particles */
};

const char* pbvr_strerror(int code);

#endif
