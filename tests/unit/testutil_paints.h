/*
 * testutil_paints.h -- the shipped multi-angle paint data
 * (tests/data/paints/derived_multiangle_lab.csv, 17 samples), read for the
 * colour and coat tests.
 */
#ifndef GONIO_TESTUTIL_PAINTS_H
#define GONIO_TESTUTIL_PAINTS_H

#include "colour/flop.h"

/* Read the shipped samples into set (initialised here); the test fails
 * with the reader's message if it refuses them. */
void test_read_paints(flop_set *set);

/* The sample of set with that name; fails the test when there is none. */
const flop_sample *test_sample_named(const flop_set *set, const char *name);

#endif
