$schema: "https://json-schema.org/draft/2020-12/schema"
description: hopperflow workflow configuration (see config/README.md)
type: object
additionalProperties: false
definitions:
  posnum: {type: number, exclusiveMinimum: 0}
  width: {type: number, exclusiveMinimum: 0}
  rates: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
  stop:
    type: object
    additionalProperties: false
    properties:
      exits: {type: integer, minimum: 1}
      transient_exits: {type: integer, minimum: 0}
      max_time: {type: number, exclusiveMinimum: 0}
      clogs: {type: integer, minimum: 1}
    required: [exits, transient_exits, max_time]
  scene_runs:
    description: a scene's runs of one driving kind, their own stop rules merged over the top-level ones and
      their own engine merged over the scene's (where the fidelity study chose a model per driving)
    type: object
    additionalProperties: false
    properties:
      engine: {$ref: "#/definitions/engine_override"}
      exits: {type: integer, minimum: 1}
      transient_exits: {type: integer, minimum: 0}
      max_time: {type: number, exclusiveMinimum: 0}
      clogs: {type: integer, minimum: 1}
  stop_override:
    description: a study's own stop rules, merged over the top-level ones
    type: object
    additionalProperties: false
    properties:
      exits: {type: integer, minimum: 1}
      transient_exits: {type: integer, minimum: 0}
      max_time: {type: number, exclusiveMinimum: 0}
      clogs: {type: integer, minimum: 1}
  engine_override:
    description: a scene's own engine parameters, merged section by section over the top-level engine
      (validated by hopperflow itself)
    type: object
  seeds:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
  axis:
    description: one value or a list of them (each keyword applies to its own type)
    type: [number, array]
    exclusiveMinimum: 0
    items: {type: number, exclusiveMinimum: 0}
    minItems: 1
  sweep:
    description: runs of one driving, its axes (compliance exit_width, rate, stiffness; fixed exit_width, g)
      each one value or a list, combined as a product; or its points listed one by one
    type: object
    additionalProperties: false
    required: [driving]
    properties:
      driving: {enum: [compliance, fixed]}
      exit_width: {$ref: "#/definitions/axis"}
      rate: {$ref: "#/definitions/axis"}
      stiffness: {$ref: "#/definitions/axis"}
      g: {$ref: "#/definitions/axis"}
      points:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          properties:
            exit_width: {$ref: "#/definitions/width"}
            rate: {$ref: "#/definitions/posnum"}
            stiffness: {$ref: "#/definitions/posnum"}
            g: {$ref: "#/definitions/posnum"}
  scene_seeds:
    description: the scene's own seeds, or n for the first n of the config's
    type: [array, integer]
    minimum: 1
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
  scene:
    description: a scene that reads runs, its sweeps by name (hopperflow.sweeps)
    type: object
    additionalProperties: false
    required: [sweeps]
    properties:
      sweeps:
        type: object
        minProperties: 1
        additionalProperties: {$ref: "#/definitions/sweep"}
      snapshots:
        description: droplet snapshots of the transient (count, and dt between them); its points are the
          scene's own
        type: object
        additionalProperties: false
        required: [count]
        properties:
          count: {type: integer, minimum: 1}
          dt: {$ref: "#/definitions/posnum"}
      engine: {$ref: "#/definitions/engine_override"}
      seeds: {$ref: "#/definitions/scene_seeds"}
      compliance: {$ref: "#/definitions/scene_runs"}
      fixed: {$ref: "#/definitions/scene_runs"}
properties:
  # where they are absent: results/<name> and figures/<name>, the name that of the config files
  # (hopperflow.workflow_config.output_folders)
  results_dir: {type: string, minLength: 1}
  figures_dir: {type: string, minLength: 1}
  engine:
    description: hopperflow engine parameters shared by every run (validated by hopperflow itself)
    type: object
    default: {}
  seeds:
    type: array
    items: {type: integer, minimum: 0}
    minItems: 1
    uniqueItems: true
    default: [1]
  compliance: {$ref: "#/definitions/stop"}
  fixed:
    allOf:
      - {$ref: "#/definitions/stop"}
      - {required: [clogs]}
  resources:
    type: object
    additionalProperties: false
    default: {simulate_runtime_min: 120, pack_runtime_min: 30, mem_mb: 2000}
    properties:
      simulate_runtime_min: {type: integer, minimum: 1, default: 120}
      pack_runtime_min: {type: integer, minimum: 1, default: 30}
      mem_mb: {type: integer, minimum: 100, default: 2000}
  experiments:
    description: data of the experimental-analysis figures (fig_ava, fig_intervalhist, fig_phase, fig_intervalfitting)
    type: object
    additionalProperties: false
    default: {data_dir: null, bootstrap: 50}
    properties:
      data_dir: {type: [string, "null"], default: null}
      bootstrap: {type: integer, minimum: 0, default: 50}
  accuracy:
    description: the speed/accuracy study (snakemake study_accuracy; hopperflow.studies.accuracy)
    type: object
    additionalProperties: false
    required: [exit_width, rates, stiffness, g, g_start, seeds, reference, methods, dts, viscous, tols,
               window, warmup, statistical, exits, transient_exits, clogs, max_time]
    properties:
      exit_width: {$ref: "#/definitions/width"}
      rates: {$ref: "#/definitions/rates"}
      stiffness: {$ref: "#/definitions/posnum"}
      g: {$ref: "#/definitions/posnum"}
      g_start: {type: number, minimum: 0, maximum: 1}
      seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 2}
      reference:
        type: object
        additionalProperties: false
        required: [method, dt, viscous, tol]
        properties:
          method: {enum: [euler, rk2, rk4]}
          dt: {$ref: "#/definitions/posnum"}
          viscous: {enum: [exact, lagged]}
          tol: {$ref: "#/definitions/posnum"}
      methods: {type: array, items: {enum: [euler, rk2, rk4]}, minItems: 1}
      dts: {$ref: "#/definitions/rates"}
      viscous: {type: array, items: {enum: [exact, lagged]}, minItems: 1}
      tols: {$ref: "#/definitions/rates"}
      adaptive:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [viscous, error_tol]
          properties:
            method: {enum: [rk4, rk2, euler]}
            dt: {type: number, exclusiveMinimum: 0}
            viscous: {enum: [exact, lagged]}
            error_tol: {type: number, exclusiveMinimum: 0}
            tol: {type: number, exclusiveMinimum: 0}
            fastforward: {type: boolean}
      fastforward: {type: array, items: {type: string}}
      window: {$ref: "#/definitions/posnum"}
      warmup: {$ref: "#/definitions/posnum"}
      statistical: {type: array, items: {type: string}}
      exits: {type: integer, minimum: 1}
      transient_exits: {type: integer, minimum: 0}
      clogs: {type: integer, minimum: 1}
      max_time: {$ref: "#/definitions/posnum"}
  calibration:
    description: the calibration study of the interval methods (snakemake study_calibration; hopperflow.studies.calibration)
    type: object
    additionalProperties: false
    required: [mean, rank]
    properties:
      seed: {type: integer, minimum: 0}
      mean:
        type: object
        additionalProperties: false
        required: [seeds, skewness, levels, methods, ensembles, replicates]
        properties:
          seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1}
          skewness: {type: array, items: {type: number, minimum: -0.99, maximum: 0.99}, minItems: 1}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          methods:
            type: array
            minItems: 1
            items: {enum: [Student t, jackknife, percentile bootstrap, bootstrap-t, BCa]}
          ensembles: {type: integer, minimum: 10}
          replicates: {type: integer, minimum: 10}
      rank:
        type: object
        additionalProperties: false
        required: [points, seeds, levels, ensembles, replicates]
        properties:
          points: {type: array, items: {type: integer, minimum: 3, maximum: 9}, minItems: 1}
          seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
          replicates: {type: integer, minimum: 10}
          spread: {type: array, items: {type: number, minimum: 1}}   # also with the points' spreads rising so many-fold
      ratio:
        type: object
        additionalProperties: false
        required: [seeds, sigmas, levels, ensembles]
        properties:
          seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1}
          sigmas: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
      sd:
        type: object
        additionalProperties: false
        required: [seeds, skewness, levels, ensembles]
        properties:
          seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1}
          skewness: {type: array, items: {type: number, minimum: 0, exclusiveMaximum: 0.995}, minItems: 1}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
      poisson:
        type: object
        additionalProperties: false
        required: [seeds, trials, rate, levels, ensembles]
        properties:
          seeds: {type: integer, minimum: 2}
          trials: {type: integer, minimum: 1}   # droplets a run
          rate: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}   # per droplet, at the band's edge
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
          dispersion: {type: array, items: {type: number, minimum: 1}, minItems: 1}   # variance over mean
      tails:   # the clogging family's tail tests (B4, B4s) on geometric sizes at the scene's points
        type: object
        additionalProperties: false
        required: [means, seeds, clogs, exits, levels, ensembles]
        properties:
          means: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 1}   # <s> at each point
          flux: {type: array, items: {type: number, exclusiveMinimum: 0}}   # droplets per flowing time, each point
          clog_time: {type: array, items: {type: number, minimum: 0}}   # time a clog holds the exit, each point
          seeds: {type: integer, minimum: 2}
          clogs: {type: integer, minimum: 1}   # a run's stop rules: clogs, droplets (the transient's too), time
          exits: {type: integer, minimum: 1}
          max_time: {type: number, exclusiveMinimum: 0}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
          power_points: {type: array, items: {type: integer, minimum: 0}}   # B4 agreeing: one point a power law
          ratio: {type: boolean}   # B2's P_clog ratio at equal <s>
      laws:   # the clogging family's law choice (B5) with <s>(w/d) drawn from a law
        type: object
        additionalProperties: false
        required: [cases, seeds, clogs, exits, levels, ensembles]
        properties:
          cases:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [law, params, widths]
              properties:
                law: {enum: [thomas_durian, thomas_durian_a2, critical]}
                params: {type: object, additionalProperties: {type: number}}   # the law's constants by name
                widths: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 4}
                flux: {type: array, items: {type: number, exclusiveMinimum: 0}}   # each width's, as in tails
                clog_time: {type: array, items: {type: number, minimum: 0}}
          seeds: {type: integer, minimum: 2}
          clogs: {type: integer, minimum: 1}
          exits: {type: integer, minimum: 1}
          max_time: {type: number, exclusiveMinimum: 0}
          levels: {type: array, items: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}, minItems: 1}
          ensembles: {type: integer, minimum: 10}
      ledger:
        type: object
        additionalProperties: false
        required: [claims, trends, seeds, level, ensembles]
        properties:
          claims: {type: integer, minimum: 1}
          trends: {type: array, items: {type: integer, minimum: 3, maximum: 9}}   # each trend claim's points
          skewness: {type: array, items: {type: number, minimum: 0, exclusiveMaximum: 0.995}, minItems: 1}
          bootstrap: {type: integer, minimum: 0}   # the ledger as it was: its claims by the percentile bootstrap
          observed: {type: boolean}   # also at each claim's observed skewness: reads the config's claims.csv
          seeds: {type: integer, minimum: 2}
          level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          ensembles: {type: integer, minimum: 10}
          replicates: {type: integer, minimum: 10}
      alpha:
        type: object
        additionalProperties: false
        required: [seeds, level, ensembles, replicates, shapes]
        properties:
          seeds: {type: array, items: {type: integer, minimum: 2}, minItems: 1}
          level: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          ensembles: {type: integer, minimum: 1}
          replicates: {type: integer, minimum: 10}
          shapes:
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [alpha, size]
              properties:
                alpha: {type: number, exclusiveMinimum: 1}
                size: {type: integer, minimum: 10}
                body: {type: number, minimum: 0, maximum: 0.95}
  scenes_study:
    description: the per-scene fidelity study (snakemake study_scenes; hopperflow.studies.scenes)
    type: object
    additionalProperties: false
    required: [seeds, models, probes, margins]
    properties:
      seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 2, uniqueItems: true}
      models:
        type: array
        minItems: 2
        items:
          type: object
          additionalProperties: false
          required: [name, engine]
          properties:
            name: {type: string, pattern: "^[A-Za-z0-9_.+-]+$"}
            engine: {$ref: "#/definitions/engine_override"}
            seeds: {type: array, items: {type: integer, minimum: 0}, minItems: 2, uniqueItems: true}
      probes:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [scene, exit_width]
          properties:
            scene: {type: string}
            exit_width: {$ref: "#/definitions/width"}
            rate: {$ref: "#/definitions/posnum"}
            stiffness: {$ref: "#/definitions/posnum"}
            g: {$ref: "#/definitions/posnum"}
            seeds:   # model -> the seeds it runs at this probe besides its own
              type: object
              additionalProperties: {type: array, items: {type: integer, minimum: 0}, minItems: 1, uniqueItems: true}
          oneOf:
            - {required: [rate, stiffness]}
            - {required: [g]}
      margins: {type: object, additionalProperties: {$ref: "#/definitions/posnum"}}
      compliance: {$ref: "#/definitions/stop_override"}
      fixed: {$ref: "#/definitions/stop_override"}
  scenes:
    description: the scenes (figures) this config draws, any subset; a figure whose scene is absent is not a
      target. A scene that reads runs declares them in its sweeps (hopperflow.sweeps); the paper's scenes add
      what their figures need
    type: object
    minProperties: 1
    additionalProperties: {$ref: "#/definitions/scene"}
    properties:
      chamber:
        type: object
        additionalProperties: false
        required: [exit_width]
        properties:
          exit_width: {$ref: "#/definitions/width"}
          engine: {$ref: "#/definitions/engine_override"}
          seeds: {$ref: "#/definitions/scene_seeds"}
      simpic:   # one snapshot at the transient's end, drawn from the first seed
        allOf: [{$ref: "#/definitions/scene"}, {required: [snapshots]}]
      intervala:   # a film of the transient
        allOf:
          - {$ref: "#/definitions/scene"}
          - required: [snapshots]
            properties: {snapshots: {required: [count, dt], properties: {count: {minimum: 2}}}}
      gravtime: {$ref: "#/definitions/scene"}
      simpdf: {$ref: "#/definitions/scene"}
      gravity: {$ref: "#/definitions/scene"}
      alpha:   # panel (a) against r at one s (sweep rates), panel (b) against s at one r (sweep stiffnesses)
        allOf:
          - {$ref: "#/definitions/scene"}
          - properties:
              sweeps:
                required: [rates, stiffnesses]
                properties:
                  rates: {properties: {stiffness: {$ref: "#/definitions/posnum"}}}
                  stiffnesses: {properties: {rate: {$ref: "#/definitions/posnum"}}}
required: [compliance, fixed, scenes]
