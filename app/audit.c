/* audit.c - re-checking stored versions: load each version, run every QA
 * check on its stored samples, store the new run, hand the row to the
 * caller; in the refs' order, on one thread or on several.
 *
 * With threads > 1 the calling thread is the only one that touches the
 * database (it loads versions and stores runs, in order) and `threads`
 * workers run tr_qa_run_checks on the loaded submissions and write each
 * run's JSON texts (tr_app__qa_rec_make, as tr_app_qa_store does); they
 * share nothing: each run reads its own submission and writes its own
 * result, so its numbers are the same bits whichever thread made it.  At
 * most 2 x threads versions are loaded at a time (a ring of slots), and
 * the run of version i is stored, and the caller's row called, only
 * after every version before it: the same rows, the same stored runs
 * and the same first error as the serial path (threads == 1, which is
 * the loop the audit always had). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app/app.h"
#include "app/app_int.h"

enum slot_state {
	S_FREE,		/* empty */
	S_LOADED,	/* version loaded, waiting for a worker */
	S_RUNNING,	/* a worker runs its checks */
	S_DONE,		/* checked (or failed): waiting to be stored */
	S_FAILED	/* loading failed: err holds why */
};

struct slot {
	enum slot_state		 state;
	size_t			 index;		/* into refs */
	struct tr_version	*v;
	struct tr_qa_run	 run;
	struct tr_app__qa_rec	 q;		/* its texts, made by the worker */
	int			 rc;
	struct tr_err		 err;
};

struct pool {
	pthread_mutex_t		 mu;
	pthread_cond_t		 work;		/* a slot became S_LOADED, or quit */
	pthread_cond_t		 done;		/* a slot became S_DONE */
	struct slot		*slots;
	size_t			 n_slots;
	size_t			 next_run;	/* the next refs index to check */
	size_t			 loaded_to;	/* refs [0, loaded_to) are loaded */
	const struct tr_qa_profile *prof;
	const char		*label;
	int			 quit;
};

int
tr_app_audit_threads_default(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);

	if (n < 1)
		return 1;
	return n > TR_APP_AUDIT_THREADS_MAX ? TR_APP_AUDIT_THREADS_MAX :
	    (int)n;
}

/* Workers take the loaded slots in refs order (next_run), so that the
 * oldest loaded version is always the one being checked first. */
static void *
worker(void *arg)
{
	struct pool *p = arg;
	struct slot *s;

	pthread_mutex_lock(&p->mu);
	for (;;) {
		while (!p->quit && p->next_run >= p->loaded_to)
			pthread_cond_wait(&p->work, &p->mu);
		if (p->quit)
			break;
		s = &p->slots[p->next_run % p->n_slots];
		p->next_run++;
		if (s->state != S_LOADED)	/* S_FAILED: nothing to run */
			continue;
		s->state = S_RUNNING;
		pthread_mutex_unlock(&p->mu);
		s->rc = tr_qa_run_checks(&s->v->sub, p->prof, &s->run, &s->err);
		if (s->rc == 0)
			s->rc = tr_app__qa_rec_make(&s->q, &s->run, p->label,
			    &s->err);
		pthread_mutex_lock(&p->mu);
		s->state = S_DONE;
		pthread_cond_broadcast(&p->done);
	}
	pthread_mutex_unlock(&p->mu);
	return NULL;
}

static void
slot_clear(struct slot *s)
{
	tr_app__qa_rec_release(&s->q);
	tr_qa_run_release(&s->run);
	memset(&s->run, 0, sizeof(s->run));
	tr_version_free(s->v);
	s->v = NULL;
	s->rc = 0;
	s->err = (struct tr_err)TR_ERR_INIT;
	s->state = S_FREE;
}

static int
audit_serial(struct tr_db *db, const struct tr_version_ref *refs, size_t n,
    const struct tr_qa_profile *prof, const char *label, const char *actor,
    tr_app_audit_row_fn row, void *arg, struct tr_err *err)
{
	size_t i;
	int rc = 0;

	for (i = 0; i < n && rc == 0; i++) {
		struct tr_version *v = NULL;
		struct tr_qa_run run;

		memset(&run, 0, sizeof(run));
		if ((rc = tr_db_load_version(db, refs[i].slug, refs[i].version,
		    0, &v, err)) < 0)
			break;
		if ((rc = tr_app_qa_store(db, &v->sub, prof, label,
		    refs[i].slug, refs[i].version, actor, &run, err)) == 0 &&
		    row != NULL)
			rc = row(arg, i, &refs[i], &run, err);
		tr_qa_run_release(&run);
		tr_version_free(v);
	}
	return rc;
}

int
tr_app_audit(struct tr_db *db, const struct tr_version_ref *refs, size_t n,
    const struct tr_qa_profile *prof, const char *label, const char *actor,
    int threads, tr_app_audit_row_fn row, void *arg, struct tr_err *err)
{
	struct pool p;
	pthread_t *tid = NULL;
	size_t i, next_load = 0, next_store = 0;
	int k, started = 0, rc = 0, stop = 0;

	if (threads < 1)
		threads = 1;
	if (threads > TR_APP_AUDIT_THREADS_MAX)
		threads = TR_APP_AUDIT_THREADS_MAX;
	if (threads == 1 || n < 2)
		return audit_serial(db, refs, n, prof, label, actor, row, arg,
		    err);

	memset(&p, 0, sizeof(p));
	p.prof = prof;
	p.label = label;
	p.n_slots = 2 * (size_t)threads;
	if ((p.slots = calloc(p.n_slots, sizeof(*p.slots))) == NULL ||
	    (tid = calloc((size_t)threads, sizeof(*tid))) == NULL) {
		free(p.slots);
		return tr_err_set(err, TR_ENOMEM, "out of memory");
	}
	for (i = 0; i < p.n_slots; i++)
		p.slots[i].err = (struct tr_err)TR_ERR_INIT;
	/* jansson seeds its hash function at its first object; seed it
	 * here, before the workers make theirs (their texts are the same
	 * whatever the seed: keys are sorted). */
	json_object_seed(0);
	pthread_mutex_init(&p.mu, NULL);
	pthread_cond_init(&p.work, NULL);
	pthread_cond_init(&p.done, NULL);
	for (k = 0; k < threads; k++) {
		if (pthread_create(&tid[k], NULL, worker, &p) != 0)
			break;
		started++;
	}
	if (started == 0) {	/* no thread to be had: the serial path */
		rc = audit_serial(db, refs, n, prof, label, actor, row, arg,
		    err);
		goto done;
	}

	while (next_store < n) {
		struct slot *s;

		/* Load ahead while a slot is free (only this thread touches
		 * the database); after a failed load, load nothing more. */
		while (!stop && next_load < n &&
		    next_load - next_store < p.n_slots) {
			struct tr_version *v = NULL;
			int lrc;

			s = &p.slots[next_load % p.n_slots];
			lrc = tr_db_load_version(db, refs[next_load].slug,
			    refs[next_load].version, 0, &v, &s->err);
			pthread_mutex_lock(&p.mu);
			s->index = next_load;
			s->v = v;
			s->rc = lrc;
			s->state = lrc < 0 ? S_FAILED : S_LOADED;
			p.loaded_to = ++next_load;
			pthread_cond_signal(&p.work);
			pthread_mutex_unlock(&p.mu);
			if (lrc < 0)
				stop = 1;
		}
		s = &p.slots[next_store % p.n_slots];
		pthread_mutex_lock(&p.mu);
		while (s->state == S_LOADED || s->state == S_RUNNING)
			pthread_cond_wait(&p.done, &p.mu);
		pthread_mutex_unlock(&p.mu);
		if (s->rc < 0) {
			*err = s->err;
			rc = s->rc;
			break;
		}
		/* The run is complete and no worker holds the slot now. */
		if ((rc = tr_db_qa_store(db, refs[next_store].slug,
		    refs[next_store].version, &s->q.rec, actor, NULL, err)) < 0)
			break;
		if (row != NULL && (rc = row(arg, next_store, &refs[next_store],
		    &s->run, err)) < 0)
			break;
		/* No worker reads a slot it has finished (they take slots at
		 * next_run, past this one), and this thread fills it again
		 * under the lock: it is cleared without holding the lock,
		 * which the workers would otherwise wait for while a version
		 * is freed. */
		slot_clear(s);
		next_store++;
	}
done:
	pthread_mutex_lock(&p.mu);
	p.quit = 1;
	pthread_cond_broadcast(&p.work);
	pthread_mutex_unlock(&p.mu);
	for (k = 0; k < started; k++)
		pthread_join(tid[k], NULL);
	for (i = 0; i < p.n_slots; i++)
		slot_clear(&p.slots[i]);
	pthread_cond_destroy(&p.done);
	pthread_cond_destroy(&p.work);
	pthread_mutex_destroy(&p.mu);
	free(p.slots);
	free(tid);
	return rc;
}
