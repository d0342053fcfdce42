#!/usr/bin/env python3
"""VTK's vtkFixedPointVolumeRayCastMapper on the same MRI head, for docs/performance.md.

Same volume (/usr/share/mricron/templates/ch2.nii.gz), the same transfer function
as examples/mri_head.json, 512x512, half-voxel samples (SampleDistance 0.5 mm,
automatic adjustment off), shading on, linear interpolation, the same camera
relative to the volume. VTK needs an OpenGL context even for this software
ray caster, so run it under a virtual X server:

    xvfb-run -a -s "-screen 0 1024x768x24" /usr/bin/python3 bench/volume_vtk.py

It prints the first frame (which includes VTK's gradient and min/max
precomputation) and the best of the following frames (ray casting only).
"""
import json
import re
import sys
import time

import vtk

HEAD = "/usr/share/mricron/templates/ch2.nii.gz"
SCENE = __file__.rsplit("/", 2)[0] + "/examples/mri_head.json"


def load_scene(path):
    text = open(path).read()
    text = re.sub(r"//[^\n]*", "", text)  # the scene format allows comments
    return json.loads(text)


def main():
    scene = load_scene(SCENE)
    vol = scene["objects"][0]
    cam = scene["camera"]
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 6

    reader = vtk.vtkNIFTIImageReader()
    reader.SetFileName(HEAD)
    reader.Update()
    image = reader.GetOutput()
    # vtkNIFTIImageReader puts the voxels at the origin and keeps the sform
    # apart; ch2's sform is a pure translation, so shifting the image by it
    # gives the same world coordinates deflect uses.
    sform = reader.GetSFormMatrix()
    image.SetOrigin(sform.GetElement(0, 3), sform.GetElement(1, 3), sform.GetElement(2, 3))

    color = vtk.vtkColorTransferFunction()
    for v, r, g, b in vol["transfer_function"]["color"]:
        color.AddRGBPoint(v, r, g, b)
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in vol["transfer_function"]["opacity"]:
        opacity.AddPoint(v, a)

    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(1.0)  # opacity per millimetre = per voxel here
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    shading = vol.get("shading", {})
    prop.SetAmbient(shading.get("ambient", 0.25))
    prop.SetDiffuse(shading.get("diffuse", 0.75))
    prop.SetSpecular(shading.get("specular", 0.2))
    prop.SetSpecularPower(shading.get("shininess", 24))

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(0.5 * vol.get("step", 0.5) / 0.5)
    mapper.SetInteractiveSampleDistance(mapper.GetSampleDistance())

    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.SetBackground(*scene.get("background", [0, 0, 0]))
    camera = renderer.GetActiveCamera()
    camera.SetPosition(*cam["position"])
    camera.SetFocalPoint(*cam["look_at"])
    camera.SetViewUp(*cam["up"])
    camera.SetViewAngle(cam["fov"])
    renderer.ResetCameraClippingRange()
    # The scene's lights, not VTK's automatic headlight: the same lighting on
    # both sides (VTK folds every light into its per-frame shading tables).
    for light in scene.get("lights", []):
        if light.get("type", "directional") != "directional":
            continue
        d = light["direction"]
        l = vtk.vtkLight()
        l.SetLightTypeToSceneLight()
        l.PositionalOff()
        l.SetPosition(-d[0], -d[1], -d[2])  # the light shines from Position towards FocalPoint
        l.SetFocalPoint(0, 0, 0)
        e = light.get("intensity", [1, 1, 1])
        peak = max(e)
        if peak <= 0:
            continue
        l.SetColor(e[0] / peak, e[1] / peak, e[2] / peak)
        l.SetIntensity(peak)
        renderer.AddLight(l)

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(scene["film"]["width"], scene["film"]["height"])

    times, cpu = [], []
    for _ in range(frames):
        start, start_cpu = time.perf_counter(), time.process_time()
        window.Render()
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    threads = mapper.GetNumberOfThreads()
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()} vtkFixedPointVolumeRayCastMapper, {threads} threads, "
          f"{window.GetSize()[0]}x{window.GetSize()[1]}, sample distance {mapper.GetSampleDistance()} mm, shading on")
    print(f"first frame {times[0] * 1e3:.1f} ms; best of the next {frames - 1}: {min(times[1:]) * 1e3:.1f} ms "
          f"({1 / min(times[1:]):.2f} fps); CPU time of that frame, all threads: {cpu[times.index(min(times[1:]))] * 1e3:.1f} ms")
    if len(sys.argv) > 2:
        shot = vtk.vtkWindowToImageFilter()
        shot.SetInput(window)
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(sys.argv[2])
        writer.SetInputConnection(shot.GetOutputPort())
        writer.Write()


if __name__ == "__main__":
    main()
