/* Region by region (pbvr_splat.h): the tiles of a frame whose pixels are
 * still noisy, and the tiles open for the next passes. */
#include "pbvr_splat.h"

void pbvr_splat_noisy_tiles(const uint64_t* exact, const float* scene_grey,
  const int32_t* passes_at, const unsigned char* shown, int w, int h, int tile, int R,
  double target, unsigned char* noisy)
{
  const int tiles_x = (w + tile - 1) / tile;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
    {
      const size_t q = (size_t)y * (size_t)w + (size_t)x;
      const size_t t = (size_t)(y / tile) * (size_t)tiles_x + (size_t)(x / tile);
      const uint64_t* e = exact + PBVR_SPLAT_EXACT * q;
      if (noisy[t] || e[3] == 0 || (shown && !shown[q]))
        continue;
      noisy[t] = pbvr_splat_pixel_error(
                   e, scene_grey ? scene_grey[q] : 0.0f, passes_at ? passes_at[q] : R) > target;
    }
}

/* 1 when a tile of the 3 x 3 around (tx, ty) is noisy. */
static int noisy_around(const unsigned char* noisy, int tiles_x, int tiles_y, int tx, int ty)
{
  for (int y = ty - 1; y <= ty + 1; y++)
    for (int x = tx - 1; x <= tx + 1; x++)
      if (x >= 0 && y >= 0 && x < tiles_x && y < tiles_y && noisy[y * tiles_x + x])
        return 1;
  return 0;
}

size_t pbvr_splat_open_tiles(
  const unsigned char* noisy, int w, int h, int tile, unsigned char* open_tiles, unsigned char* open)
{
  const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
  size_t left = 0;
  for (int ty = 0; ty < tiles_y; ty++)
    for (int tx = 0; tx < tiles_x; tx++)
    {
      unsigned char* t = open_tiles + ty * tiles_x + tx;
      *t = (unsigned char)noisy_around(noisy, tiles_x, tiles_y, tx, ty);
      left += *t;
    }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      open[(size_t)y * (size_t)w + (size_t)x] = open_tiles[(y / tile) * tiles_x + x / tile];
  return left;
}
