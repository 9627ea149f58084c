/* niff_render_png: the converters' PNG encoder (convert/png.h) for the
 * renderer's pictures and the CLI's contact sheets. */
#include "convert/png.h"
#include "render/render_internal.h"
#include "util/error.h"

int niff_render_png_available(void)
{
    return niffi_png_available();
}

void *niff_render_png(const uint8_t *rgba, uint32_t w, uint32_t h, size_t *size, niff_error *err)
{
    niffi_bytes out = {0};
    niffi_error_clear(err);
    *size = 0;
    if (!niffi_png_available()) {
        niffi_error_set(err, NIFF_E_RENDER_NO_PNG, 0, 0, "",
                        "this build of niff writes no PNG (built without libspng)");
        return NULL;
    }
    if (!rgba || w == 0 || h == 0) {
        niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "", "an empty picture");
        return NULL;
    }
    int rc = niffi_png_encode(rgba, w, h, &out);
    if (rc != 0) {
        niffi_bytes_free(&out);
        if (rc == NIFFI_PNG_NO_MEMORY)
            niffi_error_set(err, NIFF_E_OUT_OF_MEMORY, 0, 0, "", "out of memory encoding the PNG");
        else
            niffi_error_set(err, NIFF_E_INVALID_ARGUMENT, 0, 0, "",
                            "libspng refused the %ux%u picture", (unsigned)w, (unsigned)h);
        return NULL;
    }
    return niffi_bytes_take(&out, size);
}
