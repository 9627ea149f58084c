/* Name characters (§3.16): a Name or ExternalName holds printable ASCII
 * without the space, 0x21-0x7e. The checker reports the first other byte,
 * the builder refuses a name with one, the importer replaces them. */
#include "rules/rules.h"

int niffi_name_char_ok(unsigned char ch)
{
    return ch >= 0x21 && ch <= 0x7e;
}

size_t niffi_name_bad_char(const char *s)
{
    for (size_t i = 0; s[i]; i++)
        if (!niffi_name_char_ok((unsigned char)s[i])) return i;
    return NIFFI_NAME_OK;
}
