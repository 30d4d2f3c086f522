"""The store's schema under Alembic: one revision per change, in `versions/`.

`benchsuite store upgrade` applies them; the store checks the database's revision on opening.

A new revision: ``alembic -c benchsuite/migrations/alembic.ini revision -m "what changes"``, then
write its upgrade() with `op` calls that work on SQLite and PostgreSQL alike."""
