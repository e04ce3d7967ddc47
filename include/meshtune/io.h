/* meshtune io layer: the YAML gearbox config (libcyaml) with strict validation,
 * and the writers of the rating sheet. Units are converted to SI here, once. */
#ifndef MESHTUNE_IO_H
#define MESHTUNE_IO_H

#include <stdio.h>

#include "meshtune/dynamics.h"
#include "meshtune/modal.h"
#include "meshtune/model.h"

/* Loads and validates a gearbox config. On failure err names the file, the field
 * path (stages[2].pinion.teeth), the line and the accepted range, and *gb is
 * not to be used. */
mt_status mt_config_load(const char *file, mt_gearbox *gb, mt_error *err);

/* Rating sheet of every mesh, as text or JSON. */
mt_status mt_write_rating_text(FILE *fp, const mt_gearbox *gb, const mt_gearbox_rating *r);
mt_status mt_write_rating_json(FILE *fp, const mt_gearbox *gb, const mt_gearbox_rating *r);

/* Reads an external mode list (CSV, see mt_ext_list in modal.h). A relative file
 * name is taken relative to the config file's folder. */
mt_status mt_ext_modes_load(const char *config_file, const mt_ext_source *src, mt_ext_list *out, mt_error *err);

typedef enum { MT_FMT_TEXT = 0, MT_FMT_CSV, MT_FMT_JSON } mt_format;

/* The mode table: model modes merged with the external lists, by frequency. */
mt_status mt_write_modes(FILE *fp, mt_format fmt, const mt_gearbox *gb, const mt_model *m, const mt_modes *md,
                         const mt_ext_list *ext, int n_ext, int shapes);

/* Campbell outputs: every line of the diagram (campbell.csv), the crossings
 * (crossings.csv), the assessment for a review (assessment.md). */
typedef struct {
    const mt_gearbox *gb;
    const mt_modes *md;
    const mt_ext_list *ext;
    const mt_excitation_set *set;
    const mt_assessment *a;
    const mt_campbell_cfg *cfg;
    const char *axis_name;
    const char *fidelity;
} mt_campbell_out;

mt_status mt_write_campbell_csv(FILE *fp, const mt_campbell_out *c);
mt_status mt_write_crossings_csv(FILE *fp, const mt_campbell_out *c);
mt_status mt_write_assessment_md(FILE *fp, const mt_campbell_out *c);
/* Name of target t for tables ("paper-fig8 193/194", "model 1878.72 Hz"). */
void mt_target_name(const mt_campbell_out *c, int t, char *buf, size_t len);

/* Writes DIR/campbell.gp and runs gnuplot on it for DIR/campbell.svg and
 * DIR/campbell.png. MT_EIO with a message saying how to get gnuplot when it is not
 * installed (the data files are written either way). */
mt_status mt_plot_campbell(const char *dir, const mt_campbell_out *c, mt_error *err);

#endif
