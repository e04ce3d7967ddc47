/* meshtune io layer: the YAML gearbox config (libcyaml) with strict validation,
 * and the writers of the rating sheet. Units are converted to SI here, once. */
#ifndef MESHTUNE_IO_H
#define MESHTUNE_IO_H

#include <stdio.h>

#include "meshtune/model.h"

/* Loads and validates a gearbox config. On failure err names the file, the field
 * path (stages[2].pinion.teeth), the line and the accepted range, and *gb is
 * not to be used. */
mt_status mt_config_load(const char *file, mt_gearbox *gb, mt_error *err);

/* Rating sheet of every mesh, as text or JSON. */
mt_status mt_write_rating_text(FILE *fp, const mt_gearbox *gb, const mt_gearbox_rating *r);
mt_status mt_write_rating_json(FILE *fp, const mt_gearbox *gb, const mt_gearbox_rating *r);

#endif
