#!/usr/bin/python3
"""A design tool that is not C++: submits a study over gRPC from Python and reads its results.

Starts its own furrow-server (ephemeral port, temporary database) with one local worker on the
synthetic test runner, so it checks the API, not the physics.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--stubs", required=True)
    ap.add_argument("--build", required=True)
    args = ap.parse_args()
    sys.path.insert(0, args.stubs)
    import grpc
    from furrow.v1 import spec_pb2, study_service_pb2, study_service_pb2_grpc
    # health_pb2 lives under grpc/health/v1, which the installed grpc package shadows: load it by
    # path, and call the method without the generated stub (which imports by that name).
    import importlib.util
    def load(name, *path):
        loader = importlib.util.spec_from_file_location(name, os.path.join(args.stubs, *path))
        module = importlib.util.module_from_spec(loader)
        loader.loader.exec_module(module)
        return module
    health_pb2 = load("furrow_health_pb2", "grpc", "health", "v1", "health_pb2.py")
    reflection_pb2 = load("furrow_reflection_pb2", "grpc", "reflection", "v1alpha",
                          "reflection_pb2.py")

    with tempfile.TemporaryDirectory() as tmp:
        server = subprocess.Popen(
            [os.path.join(args.build, "server", "furrow-server"), "--port=0",
             "--db=" + os.path.join(tmp, "furrow.db"), "--lease-seconds=2", "--workers=1",
             "--worker-arg=--runner=synthetic", "--worker-arg=--synthetic-seconds=0.3"],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            line = server.stdout.readline()
            assert line.startswith("listening on "), line
            address = line.split()[-1]
            channel = grpc.insecure_channel(address)

            check = channel.unary_unary(
                "/grpc.health.v1.Health/Check",
                request_serializer=health_pb2.HealthCheckRequest.SerializeToString,
                response_deserializer=health_pb2.HealthCheckResponse.FromString)
            status = check(health_pb2.HealthCheckRequest(service=""), timeout=10).status
            assert status == health_pb2.HealthCheckResponse.SERVING, status

            # Server reflection lists the furrow services (what grpcurl-style tools rely on).
            reflect = channel.stream_stream(
                "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
                request_serializer=reflection_pb2.ServerReflectionRequest.SerializeToString,
                response_deserializer=reflection_pb2.ServerReflectionResponse.FromString)
            answers = list(reflect(iter([reflection_pb2.ServerReflectionRequest(list_services="")]),
                                   timeout=10))
            names = {s.name for s in answers[0].list_services_response.service}
            for wanted in ("furrow.v1.StudyService", "furrow.v1.DatasetService",
                           "furrow.v1.WorkerService", "grpc.health.v1.Health"):
                assert wanted in names, names

            studies = study_service_pb2_grpc.StudyServiceStub(channel)
            spec = spec_pb2.StudySpec(
                name="python depth sweep", kind=spec_pb2.STUDY_KIND_SWEEP,
                fidelity=spec_pb2.FIDELITY_TEST, seed=5,
                soil=spec_pb2.Soil(preset="sandy_loam"),
                tools=[spec_pb2.Tool(disc=spec_pb2.Disc())],
                grid=spec_pb2.Grid(base=spec_pb2.OperatingPoint(speed_m_s=2.22, gang_angle_deg=10),
                                   depth_m=[0.03, 0.04, 0.05]),
                measure=spec_pb2.MeasureSpec(history_every_n_steps=20))
            reply = studies.SubmitStudy(study_service_pb2.SubmitStudyRequest(spec=spec), timeout=10)

            # A bad request is refused with INVALID_ARGUMENT naming the field.
            bad = spec_pb2.StudySpec()
            bad.CopyFrom(spec)
            bad.grid.depth_m.append(-1.0)
            try:
                studies.SubmitStudy(study_service_pb2.SubmitStudyRequest(spec=bad), timeout=10)
                raise AssertionError("negative depth accepted")
            except grpc.RpcError as e:
                assert e.code() == grpc.StatusCode.INVALID_ARGUMENT, e.code()
                assert e.details().startswith("grid.depth_m[3]"), e.details()

            deadline = time.time() + 60
            while True:
                study = studies.GetStudy(study_service_pb2.GetStudyRequest(study_id=reply.study_id),
                                         timeout=10)
                if study.state in (study_service_pb2.STUDY_STATE_SUCCEEDED,
                                   study_service_pb2.STUDY_STATE_FAILED):
                    break
                assert time.time() < deadline, "study did not finish"
                time.sleep(0.2)
            assert study.state == study_service_pb2.STUDY_STATE_SUCCEEDED, study

            results = studies.GetResults(
                study_service_pb2.GetResultsRequest(study_id=reply.study_id), timeout=10)
            assert len(results.runs) == 3
            depths = [r.spec.point.depth_m for r in results.runs]
            assert depths == [0.03, 0.04, 0.05], depths
            for r in results.runs:
                assert r.state == study_service_pb2.RUN_STATE_SUCCEEDED, r.error
                assert r.summary.fidelity == "synthetic"
                assert r.summary.model_version == "synthetic-test-double"
                assert r.summary.seed == 5
            samples = sum(len(c.samples) for c in studies.GetHistory(
                study_service_pb2.GetHistoryRequest(run_id=results.runs[0].run_id), timeout=10))
            assert samples == 2000 // 20, samples
            print("python client: study %s, %d runs, history %d samples" %
                  (reply.study_id, len(results.runs), samples))
        finally:
            server.terminate()
            server.wait(timeout=20)


if __name__ == "__main__":
    main()
