/* app_int.h - inside the service layer: a QA run made ready to store
 * (app/qa.c), so that an audit's workers can write its JSON texts and
 * the thread that owns the database only stores them (app/audit.c). */
#ifndef TR_APP_APP_INT_H
#define TR_APP_APP_INT_H

#include "db/db.h"
#include "qa/qa.h"

struct tr_app__qa_rec {
	struct tr_db_qa_run	 rec;		/* what tr_db_qa_store takes */
	struct tr_db_qa_result	 res[TR_QA_N_RULES];
	char			 ruleset[64];
	char			*texts[TR_QA_N_RULES + 2];	/* owned */
	size_t			 nt;
};

/* Fill *q from run (borrowed: it must outlive *q) under the profile
 * label: the JSON texts of the parameters, the derived quantities and
 * each result's metrics.  *q is released with tr_app__qa_rec_release
 * whatever the return value.  Returns 0 or TR_ENOMEM. */
int	tr_app__qa_rec_make(struct tr_app__qa_rec *q,
	    const struct tr_qa_run *run, const char *label, struct tr_err *err);
void	tr_app__qa_rec_release(struct tr_app__qa_rec *q);

#endif
