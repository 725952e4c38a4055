"""Independent read-back of a bridgedyn MCAP file with the `mcap` package.

Usage: python3 read_mcap.py RUN.mcap SUMMARY.json
Checks the channels and their encodings, strictly increasing log times, and
that the peaks in the messages equal the summary's. Exits non-zero on failure.
"""
import json
import sys

from mcap.reader import make_reader


def fail(message):
    print(f"read_mcap: {message}", file=sys.stderr)
    sys.exit(1)


def main(mcap_path, summary_path):
    with open(summary_path) as f:
        summary = json.load(f)
    with open(mcap_path, "rb") as f:
        reader = make_reader(f)
        info = reader.get_summary()
        channels = {c.topic: c for c in info.channels.values()}
        for topic in ("/vehicle", "/midspan", "/modes"):
            if topic not in channels:
                fail(f"missing channel {topic}")
            channel = channels[topic]
            if channel.message_encoding != "json":
                fail(f"{topic}: message encoding {channel.message_encoding}")
            if info.schemas[channel.schema_id].encoding != "jsonschema":
                fail(f"{topic}: schema encoding {info.schemas[channel.schema_id].encoding}")
        last = {}
        force = []
        afd = {}
        afm = {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if message.log_time <= last.get(channel.topic, -1):
                fail(f"{channel.topic}: log time {message.log_time} not increasing")
            last[channel.topic] = message.log_time
            data = json.loads(message.data)
            if abs(data["t"] * 1e9 - message.log_time) > 1.0:
                fail(f"{channel.topic}: log time {message.log_time} is not t = {data['t']}")
            if channel.topic == "/vehicle":
                force.append(data["interaction_force"])
            elif channel.topic == "/midspan":
                for k, point in enumerate(data["points"]):
                    afd[k] = max(afd.get(k, -1e300), point["afd"])
                    afm[k] = max(afm.get(k, -1e300), point["afm"])
        if max(force) != summary["interaction_force"]["max"]:
            fail(f"max R/(Mg) {max(force)} != summary {summary['interaction_force']['max']}")
        if min(force) != summary["interaction_force"]["min"]:
            fail(f"min R/(Mg) {min(force)} != summary {summary['interaction_force']['min']}")
        for k, point in enumerate(summary["points"]):
            if afd[k] != point["afd_max"] or afm[k] != point["afm_max"]:
                fail(f"point {k}: AFD {afd[k]} AFM {afm[k]} != summary {point['afd_max']} {point['afm_max']}")
        names = [m.name for m in reader.iter_metadata()]
        if "bridgedyn" not in names:
            fail(f"metadata records {names}")
        attachments = [a.name for a in reader.iter_attachments()]
        if "config.toml" not in attachments:
            fail(f"attachments {attachments}")
    print(f"read_mcap: ok, {len(force)} samples")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
