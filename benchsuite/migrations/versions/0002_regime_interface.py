"""Regime and interface as columns (filled from each record), so `runs --regime/--interface`
filter in the database; an index for the filters every sweep asks; the old `meta` table goes,
the revision lives in `alembic_version`."""

import json

import sqlalchemy as sa
from alembic import op

revision = "0002"
down_revision = "0001"


def upgrade() -> None:
    with op.batch_alter_table("runs") as batch:
        batch.add_column(sa.Column("regime", sa.Text, nullable=False, server_default=""))
        batch.add_column(sa.Column("interface", sa.Text, nullable=False, server_default=""))
    runs = sa.table("runs", sa.column("key"), sa.column("record"), sa.column("regime"), sa.column("interface"))
    conn = op.get_bind()
    for key, text in conn.execute(sa.select(runs.c.key, runs.c.record)).all():
        record = json.loads(text)
        conn.execute(runs.update().where(runs.c.key == key).values(
            regime=record.get("regime", ""), interface=record.get("interface", "")))
    op.create_index("runs_task_status", "runs", ["task", "status"])
    op.drop_table("meta")
