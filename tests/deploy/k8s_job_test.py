#!/usr/bin/python3
"""What can be checked of deploy/k8s without a cluster: both manifests parse as the Jobs they
claim to be (Indexed, completions = parallelism = SHARDS, the shard taken from
JOB_COMPLETION_INDEX, the shared volume at /data), and their container commands, run here as
the pods would run them (one per index, with the volume's path in place of /data), give a
complete summary. Building the image (deploy/Dockerfile) needs a registry and is not done here.
Usage: k8s_job_test.py BIN_DIR SOURCE_DIR"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

BIN, SOURCE = (os.path.realpath(p) for p in sys.argv[1:3])
K8S = os.path.join(SOURCE, "deploy", "k8s")


def load(name):
    with open(os.path.join(K8S, name), encoding="utf-8") as f:
        docs = list(yaml.safe_load_all(f))
    assert len(docs) == 1, f"{name}: one document expected"
    return docs[0]


def container(job):
    (c,) = job["spec"]["template"]["spec"]["containers"]
    return c


class Manifests(unittest.TestCase):
    def test_the_batch_job_is_indexed_with_one_pod_per_shard(self):
        job = load("uvd-batch-job.yaml")
        self.assertEqual((job["apiVersion"], job["kind"]), ("batch/v1", "Job"))
        spec = job["spec"]
        self.assertEqual(spec["completionMode"], "Indexed")
        env = {e["name"]: e["value"] for e in container(job)["env"]}
        self.assertEqual(spec["completions"], int(env["SHARDS"]))
        self.assertEqual(spec["parallelism"], spec["completions"])
        self.assertIn('--shard "$JOB_COMPLETION_INDEX/$SHARDS"', container(job)["args"][0])
        mounts = {m["name"]: m["mountPath"] for m in container(job)["volumeMounts"]}
        self.assertEqual(mounts, {"data": "/data"})
        self.assertIn(spec["template"]["spec"]["restartPolicy"], ("OnFailure", "Never"))

    def test_the_summary_job_reads_the_same_volume(self):
        job = load("uvd-batch-summary.yaml")
        self.assertEqual(job["kind"], "Job")
        self.assertEqual(container(job)["image"], container(load("uvd-batch-job.yaml"))["image"])
        self.assertEqual(container(job)["command"][:3], ["uvd", "batch", "summary"])


class PodsRunHere(unittest.TestCase):
    def test_every_index_then_the_summary_cover_the_dataset(self):
        job, summary = load("uvd-batch-job.yaml"), load("uvd-batch-summary.yaml")
        with tempfile.TemporaryDirectory() as volume:
            media = os.path.join(volume, "media")
            subprocess.run([os.path.join(BIN, "make_test_media"), os.path.join(media, "img"),
                            os.path.join(media, "scene.mp4")], check=True,
                           stdout=subprocess.DEVNULL)
            for i in range(5):
                os.makedirs(os.path.join(volume, "dataset", f"ep{i}"))
                shutil.copy(os.path.join(media, "scene.mp4"),
                            os.path.join(volume, "dataset", f"ep{i}", "video.mp4"))
            with open(os.path.join(volume, "manifest.tsv"), "w", encoding="utf-8") as f:
                subprocess.run([os.path.join(BIN, "uvd"), "batch", "manifest",
                                os.path.join(volume, "dataset")], check=True, stdout=f,
                               stderr=subprocess.DEVNULL)
            c = container(job)
            env = dict(os.environ, PATH=BIN + os.pathsep + os.environ["PATH"],
                       **{e["name"]: e["value"] for e in c["env"]})
            script = c["args"][0].replace("/data", volume)
            for index in range(job["spec"]["completions"]):
                subprocess.run(c["command"] + [script], check=True, stdout=subprocess.DEVNULL,
                               env=dict(env, JOB_COMPLETION_INDEX=str(index)))
            command = [a.replace("/data", volume) for a in container(summary)["command"]]
            subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL)
            with open(os.path.join(volume, "out", "index.json"), encoding="utf-8") as f:
                index = json.load(f)
            self.assertEqual(index["ok"], 5)
            self.assertEqual(index["missing"], [])
            self.assertEqual(sorted(s["shard"] for s in index["shards"]), [0, 1, 2, 3])
            self.assertEqual(sorted(e["id"] for e in index["episodes"]),
                             [f"ep{i}" for i in range(5)])


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
