/*---------------------------------------------------------------------------*\
Application
    fracpipeDarcyFoam

Description
    Slightly compressible single-phase Darcy flow (fracpipe, DESIGN.md 5):

        phi c_t dp/dt = div(K/mu grad p) + q_wells

    with a diagonal permeability K = (kx ky kz) (volVectorField, m^2), porosity
    (volScalarField) and p (Pa) read from the start time folder, mu and c_t from
    constant/transportProperties, and Peaceman wells from constant/wells (see
    wells.H). Backward Euler; two-point fluxes with distance-weighted harmonic
    face permeabilities (the same discretisation as fracpipe's built-in solver);
    no-flow outer boundaries (zeroGradient p). BHP wells are implicit; a
    single-cell rate well is an exact source; a multi-cell rate well solves for
    its flowing pressure by superposition (one extra solve per such well, done
    once while the time step stays the same).

    Mass balance: each step, after the linear solve, the residual is evaluated
    in flux form (T_f (p_n - p_o) per face, accumulation from p - p_old, wells
    from lambda (p_w - p)) and a correction is solved for (pCorr, from zero)
    and added until |accumulation - well volume| is at most massBalance
    tolerance (system/fvSolution, default 1e-7) times the step's flow, at most
    maxCorrections (default 10) times, and while each correction still at
    least halves the imbalance (below that the rounding of the stored
    pressures rules). OpenFOAM's own residual, diag p_i - sum T p_j, has a
    round-off of eps T |p| per cell, which with fracture transmissibilities
    and p ~ 1e7 Pa is about a step's flow: the plain solve's balance stalls at
    ~1e-5 whatever the tolerance (and in a tight matrix a 1e-10 normalised
    residual can be met by p_old itself). The pressure is solved for relative
    to the first BHP well's pressure (or the first multi-cell rate well's
    flowing pressure, re-shifted each step), so a well's rate lambda (p_w - p)
    in a fracture cell is not limited by the spacing of doubles near 1e7 Pa.

    Writes per step postProcessing/wells.csv (time,well,mode,rate,bhp; rate in
    m^3/s, injection positive) and postProcessing/balance.csv
    (time,accumulation,injected,relative_error), both with 17 digits. A
    restart (startFrom latestTime) keeps the rows up to the start time and
    appends.

    Runs serial or in parallel (decomposePar, then mpirun -np N
    fracpipeDarcyFoam -parallel, then reconstructPar): each well completion
    lives on one processor (wells.H), well rates, flowing pressures and the
    mass balance are reduced over the processors, the face coefficients on
    processor boundaries are the same harmonic averages as on internal faces,
    and the master alone writes postProcessing/ in the case folder (not in
    processorN/), with the same rows as a serial run.

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "zeroGradientFvPatchFields.H"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "wells.H"

// Keeps the header and the rows whose first column is at most tKeep, drops the rest
// (rows written after the time a restart starts from), and reopens for appending.
static void openLog
(
    std::ofstream& os,
    const fileName& path,
    const std::string& header,
    scalar tKeep
)
{
    std::vector<std::string> kept;
    {
        std::ifstream in(path);
        std::string line;
        bool first = true;
        while (std::getline(in, line))
        {
            if (first)
            {
                first = false;
                continue;
            }
            std::istringstream ls(line);
            double t = 0;
            ls >> t;
            if (ls && t <= tKeep)
            {
                kept.push_back(line);
            }
        }
    }
    os.open(path, std::ios::out | std::ios::trunc);
    os << header << '\n';
    for (const std::string& l : kept)
    {
        os << l << '\n';
    }
    os << std::setprecision(17);
}

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Slightly compressible single-phase Darcy flow with Peaceman wells"
        " (fracpipe)."
    );

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "createFields.H"

    // Sums of per-processor contributions (a no-op in a serial run).
    auto sumAll = [](scalarList& v)
    {
        Pstream::listCombineGather(v, plusEqOp<scalar>());
        Pstream::listCombineScatter(v);
    };

    List<DarcyWell> wells = readWells(mesh, K, mu.value());
    const scalarField& V = mesh.V();

    // The pressure is solved for as pS = p - pShift, pShift the first BHP well's
    // pressure (0 without one); p = pS + pShift is what is written. A BHP well in a
    // fracture cell (WI/mu ~1e-6..1e-5 m^3/(Pa s)) keeps its cells within
    // millipascals of p_w, so with the absolute p (~1e7 Pa, spacing 2e-9 Pa) its rate
    // lambda (p_w - p) would be known to eps p / (p - p_w) only (measured 3.6e-6 of
    // the rate); relative to p_w the well cells' pressures are exact to eps of that
    // difference. Storage and fluxes see differences only, so nothing else changes.
    // Without a BHP well the shift follows the first multi-cell rate well: after each
    // step's first solve pS is re-shifted to that well's flowing pressure (a constant
    // subtracted from pS and its old time: differences, fluxes and accumulation
    // unchanged).
    scalar pShift = 0;
    bool followRateWell = true;
    forAll(wells, wi)
    {
        if (!wells[wi].rateControl)
        {
            pShift = wells[wi].value;
            followRateWell = false;
            break;
        }
    }
    volScalarField pS
    (
        IOobject("pS", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
        mesh,
        dimensionedScalar(dimPressure, Zero),
        p.boundaryField().types()
    );
    pS.primitiveFieldRef() = p.primitiveField() - pShift;
    pS.correctBoundaryConditions();

    // Constant well terms (per unit volume): implicit coefficients of every BHP well
    // and multi-cell rate well, explicit sources of BHP wells and single-cell rate
    // wells.
    volScalarField::Internal wellSp
    (
        IOobject("wellSp", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(inv(dimPressure*dimTime), Zero)
    );
    volScalarField::Internal wellSu
    (
        IOobject("wellSu", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar(inv(dimTime), Zero)
    );
    DynamicList<label> multiRate;
    forAll(wells, wi)
    {
        const DarcyWell& w = wells[wi];
        if (w.cells.size())
        {
            // Pout: in parallel every processor names its own (local) cells.
            Pout<< "Well " << w.name << ": " << (w.rateControl ? "rate " : "bhp ")
                << w.value << ", cells " << w.cells << ", WI/mu " << w.lambda << endl;
        }
        if (w.rateControl && w.nCells == 1)
        {
            if (w.cells.size())
            {
                wellSu[w.cells[0]] += w.value/V[w.cells[0]];
            }
            continue;
        }
        forAll(w.cells, i)
        {
            const label c = w.cells[i];
            wellSp[c] += w.lambda[i]/V[c];
            if (!w.rateControl)
            {
                wellSu[c] += w.lambda[i]*(w.value - pShift)/V[c];
            }
        }
        if (w.rateControl)
        {
            multiRate.append(wi);
        }
    }

    auto assemble = [&](volScalarField& f)
    {
        return tmp<fvScalarMatrix>
        (
            fvm::Sp(storage/runTime.deltaT(), f)
          - fvm::laplacian(Tf, f)
          + fvm::Sp(wellSp, f)
        );
    };

    // Responses of p to a unit flowing pressure of each multi-cell rate well.
    PtrList<volScalarField> response(multiRate.size());
    scalar responseDeltaT = -1;

    // Solves assemble(f) == rhs with the multi-cell rate wells' flowing pressures as
    // unknowns: f with those wells at p_w = 0, the responses to a unit p_w (once per
    // time step size), then p_w from sum_c lambda_c (pw_r - f_c - sum_s pw_s g_s,c)
    // = target_r and f += sum_s pw_s g_s. With f starting from zero and rhs a
    // residual, the same solve gives a correction (targets: the rate residuals).
    auto solveStep =
    [&]
    (
        volScalarField& f,
        const volScalarField::Internal& rhs,
        const scalarList& target,
        scalarList& pwOut
    )
    {
        const scalar dt = runTime.deltaTValue();
        fvScalarMatrix fEqn(assemble(f) == rhs);
        // a correction (pCorr) with its own solver settings when fvSolution has them
        const word dictName =
            mesh.solutionDict().subDict("solvers").found(f.name()) ? f.name() : word("p");
        fEqn.solve(mesh.solverDict(dictName));
        if (!multiRate.size())
        {
            return;
        }
        if (responseDeltaT != dt)
        {
            forAll(multiRate, r)
            {
                const DarcyWell& w = wells[multiRate[r]];
                response.set
                (
                    r,
                    new volScalarField
                    (
                        IOobject("response_" + w.name, runTime.timeName(), mesh),
                        mesh,
                        dimensionedScalar(dimPressure, Zero),
                        zeroGradientFvPatchScalarField::typeName
                    )
                );
                volScalarField::Internal g
                (
                    IOobject("rhs", runTime.timeName(), mesh),
                    mesh,
                    dimensionedScalar(inv(dimTime), Zero)
                );
                forAll(w.cells, i)
                {
                    g[w.cells[i]] = w.lambda[i]/V[w.cells[i]];
                }
                fvScalarMatrix gEqn(assemble(response[r]) == g);
                gEqn.solve(mesh.solverDict("p"));
            }
            responseDeltaT = dt;
        }
        // (the sums over cells of every processor: packed, reduced, unpacked)
        const label n = multiRate.size();
        scalarList sums(n*(n + 1), Zero);  // a row by row, then b
        forAll(multiRate, r)
        {
            const DarcyWell& w = wells[multiRate[r]];
            forAll(w.cells, i)
            {
                const label c = w.cells[i];
                sums[n*n + r] += w.lambda[i]*f[c];
                sums[n*r + r] += w.lambda[i];
                forAll(multiRate, s)
                {
                    sums[n*r + s] -= w.lambda[i]*response[s][c];
                }
            }
        }
        sumAll(sums);
        List<scalarList> a(n, scalarList(n, Zero));
        scalarList b(n, Zero);
        forAll(multiRate, r)
        {
            b[r] = target[r] + sums[n*n + r];
            forAll(multiRate, s)
            {
                a[r][s] = sums[n*r + s];
            }
        }
        pwOut = solveDense(a, b);
        forAll(multiRate, s)
        {
            f.primitiveFieldRef() += pwOut[s]*response[s].primitiveField();
        }
        f.correctBoundaryConditions();
    };

    // Per-step mass balance (system/fvSolution massBalance): corrections until the
    // summed |residual| is at most tolerance times the step's net flow, at most
    // maxCorrections of them.
    const dictionary balanceDict =
        mesh.solutionDict().subOrEmptyDict("massBalance");
    const scalar balanceTol = balanceDict.lookupOrDefault<scalar>("tolerance", 1e-7);
    const label maxBalanceCorr =
        balanceDict.lookupOrDefault<label>("maxCorrections", 10);

    // postProcessing/ of the case folder (globalPath: not processorN/ in parallel),
    // written by the master only.
    const bool writer = Pstream::master();
    const fileName postDir = runTime.globalPath()/"postProcessing";
    const scalar tKeep = runTime.value() + 0.5*runTime.deltaTValue();
    std::ofstream wellsCsv;
    std::ofstream balanceCsv;
    if (writer)
    {
        mkDir(postDir);
        openLog(wellsCsv, postDir/"wells.csv", "time,well,mode,rate,bhp", tKeep);
        openLog
        (
            balanceCsv, postDir/"balance.csv",
            "time,accumulation,injected,relative_error", tKeep
        );
    }

    Info<< "\nStarting time loop\n" << endl;
    while (runTime.loop())
    {
        Info<< "Time = " << runTime.timeName() << nl;
        const scalar dt = runTime.deltaTValue();

        // assemble -> solve (pressure with rate wells at p_w = 0, then responses)
        const volScalarField::Internal rhs0
        (
            "rhs0", storage/runTime.deltaT()*pS.oldTime()() + wellSu
        );
        scalarList targets(multiRate.size(), Zero);
        forAll(multiRate, r)
        {
            targets[r] = wells[multiRate[r]].value;
        }
        scalarList pw(multiRate.size(), Zero);
        solveStep(pS, rhs0, targets, pw);
        if (followRateWell && multiRate.size())
        {
            // re-shift to this step's flowing pressure of the first rate well
            const scalar d = pw[0];
            pS.primitiveFieldRef() -= d;
            pS.correctBoundaryConditions();
            pS.oldTime().primitiveFieldRef() -= d;
            pS.oldTime().correctBoundaryConditions();
            forAll(pw, k)
            {
                pw[k] -= d;
            }
            pShift += d;
        }

        // Mass-balance corrections (iterative refinement). The Krylov solver's
        // residual is evaluated as diag*p_i - sum T p_j: with fracture
        // transmissibilities ~1e11 times the storage term and p ~ 1e7 Pa, its
        // round-off (eps T |p| per cell) is far above the step's flow, so no
        // tolerance makes the pressure conservative. The true residual is computed
        // here in flux form (T (p_j - p_i), accumulation from p - p_old, wells
        // from lambda (p_w - p)), whose round-off scales with the pressure
        // differences instead, and the correction is solved for and added until
        // the summed |residual| is below balanceTolerance times the step's flow.
        label nCorr = 0;
        scalar ratio = 0;
        scalar lastRatio = GREAT;
        bool stalled = false;
        scalar gross = 0;
        for (;;)
        {
            scalarField r(mesh.nCells(), Zero);
            scalarList rw(multiRate.size(), Zero);
            scalar flow = 0;     // net well rate (m^3/s)
            scalar accRate = 0;  // net accumulation rate (m^3/s)
            {
                const scalarField& pc = pS.primitiveField();
                const scalarField& po = pS.oldTime().primitiveField();
                const surfaceScalarField flux(Tf*mesh.magSf()*fvc::snGrad(pS));
                const scalarField& fi = flux.primitiveField();
                const labelUList& own = mesh.owner();
                const labelUList& nei = mesh.neighbour();
                forAll(fi, facei)
                {
                    r[own[facei]] += fi[facei];
                    r[nei[facei]] -= fi[facei];
                }
                forAll(flux.boundaryField(), patchi)
                {
                    if (mesh.boundary()[patchi].coupled())
                    {
                        const scalarField& pf = flux.boundaryField()[patchi];
                        const labelUList& fc = mesh.boundary()[patchi].faceCells();
                        forAll(pf, i)
                        {
                            r[fc[i]] += pf[i];
                        }
                    }
                }
                forAll(pc, c)
                {
                    const scalar acc = storage[c]*V[c]*(pc[c] - po[c])/dt;
                    r[c] -= acc;
                    accRate += acc;
                }
                forAll(wells, wi)
                {
                    const DarcyWell& w = wells[wi];
                    if (w.rateControl && w.nCells == 1)
                    {
                        if (w.cells.size())
                        {
                            r[w.cells[0]] += w.value;
                        }
                        flow += w.cells.size() ? w.value : 0;
                        continue;
                    }
                    scalar pwi = w.value - pShift;
                    label ri = -1;
                    if (w.rateControl)
                    {
                        ri = multiRate.find(wi);
                        pwi = pw[ri];
                    }
                    forAll(w.cells, i)
                    {
                        const scalar q = w.lambda[i]*(pwi - pc[w.cells[i]]);
                        r[w.cells[i]] += q;
                        flow += q;
                        if (ri >= 0)
                        {
                            rw[ri] += q;
                        }
                    }
                }
            }
            scalarList sums(4 + multiRate.size(), Zero);
            sums[0] = sum(r);
            sums[3] = sum(mag(r));
            sums[1] = flow;
            sums[2] = accRate;
            forAll(rw, k)
            {
                sums[4 + k] = rw[k];
            }
            sumAll(sums);
            scalar net = mag(sums[0]);
            forAll(multiRate, k)
            {
                rw[k] = wells[multiRate[k]].value - sums[4 + k];
                net += mag(rw[k]);
            }
            const scalar flowScale =
                max(max(mag(sums[1]), mag(sums[2])), VSMALL);
            ratio = net/flowScale;
            gross = sums[3]/flowScale;
            // A correction that no longer halves the imbalance has hit the
            // rounding of the stored pressures (e.g. a BHP well in a fracture
            // cell: its rate is lambda (p_w - p) with p within millipascals of
            // p_w, so it is known to ~eps p / (p - p_w) only).
            stalled = nCorr > 0 && ratio > 0.5*lastRatio;
            if (ratio <= balanceTol || nCorr >= maxBalanceCorr || stalled)
            {
                break;
            }
            lastRatio = ratio;
            ++nCorr;
            volScalarField::Internal rhs
            (
                IOobject("rhsCorr", runTime.timeName(), mesh),
                mesh,
                dimensionedScalar(inv(dimTime), Zero)
            );
            rhs.field() = r/V;
            volScalarField e
            (
                IOobject("pCorr", runTime.timeName(), mesh),
                mesh,
                dimensionedScalar(dimPressure, Zero),
                p.boundaryField().types()
            );
            scalarList dpw(multiRate.size(), Zero);
            solveStep(e, rhs, rw, dpw);
            pS.primitiveFieldRef() += e.primitiveField();
            pS.correctBoundaryConditions();
            forAll(pw, k)
            {
                pw[k] += dpw[k];
            }
        }
        forAll(multiRate, k)
        {
            wells[multiRate[k]].bhp = pw[k] + pShift;
        }
        Info<< "    mass-balance corrections " << nCorr << ", |sum residual| / flow "
            << ratio << ", sum |residual| / flow " << gross << nl;
        if (ratio > balanceTol)
        {
            WarningInFunction
                << "time " << runTime.timeName() << ": |sum residual| / flow "
                << ratio << " above massBalance tolerance " << balanceTol << " after "
                << nCorr << " corrections" << (stalled ? " (stalled)" : "") << endl;
        }

        // check: well rates and the mass balance of the step
        // (local parts, one reduction for all wells: the flowing pressure of a
        // single-cell rate well comes from its one processor, rates are sums)
        scalarList part(wells.size(), Zero);
        forAll(wells, wi)
        {
            DarcyWell& w = wells[wi];
            if (w.rateControl && w.nCells == 1)
            {
                if (w.cells.size())
                {
                    part[wi] = pS[w.cells[0]] + w.value/w.lambda[0];
                }
            }
            else
            {
                // the flowing pressure relative to pShift (exact for a BHP well;
                // for a multi-cell rate well the solved pw, not bhp - pShift)
                scalar pwS = w.value - pShift;
                if (!w.rateControl)
                {
                    w.bhp = w.value;
                }
                else
                {
                    pwS = pw[multiRate.find(wi)];
                }
                forAll(w.cells, i)
                {
                    part[wi] += w.lambda[i]*(pwS - pS[w.cells[i]]);
                }
            }
        }
        sumAll(part);
        scalar wellVolume = 0;
        forAll(wells, wi)
        {
            DarcyWell& w = wells[wi];
            if (w.rateControl && w.nCells == 1)
            {
                w.rate = w.value;
                w.bhp = part[wi] + pShift;
            }
            else
            {
                w.rate = part[wi];
            }
            wellVolume += w.rate*dt;
            if (writer)
            {
                wellsCsv << runTime.value() << ',' << w.name << ','
                    << (w.rateControl ? "rate" : "bhp") << ',' << w.rate << ','
                    << w.bhp << '\n';
            }
            Info<< "    well " << w.name << ": rate " << w.rate << " m^3/s, bhp "
                << w.bhp << " Pa" << nl;
        }
        const scalar accumulation =
            gSum(storage.field()*V*(pS.primitiveField() - pS.oldTime().primitiveField()));
        const scalar scale = max(max(mag(accumulation), mag(wellVolume)), VSMALL);
        const scalar balance = mag(accumulation - wellVolume)/scale;
        if (writer)
        {
            balanceCsv << runTime.value() << ',' << accumulation << ',' << wellVolume
                << ',' << balance << '\n';
            wellsCsv.flush();
            balanceCsv.flush();
        }
        Info<< "    mass balance: accumulation " << accumulation << " m^3, wells "
            << wellVolume << " m^3, relative error " << balance << nl;

        p.primitiveFieldRef() = pS.primitiveField() + pShift;
        p.correctBoundaryConditions();
        runTime.write();
        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;
    return 0;
}
